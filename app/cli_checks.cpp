#include "app/cli_checks.hpp"

#include <cctype>
#include <vector>

namespace repose {

namespace {

std::string command_names(CLI::App& app) {
    std::string names;
    for (CLI::App* c : app.get_subcommands([](CLI::App*) { return true; }))
        names += (names.empty() ? "" : ", ") + c->get_name();
    return names;
}

CLI::App* subcommand_named(CLI::App& app, const std::string& name) {
    for (CLI::App* c : app.get_subcommands([](CLI::App*) { return true; }))
        if (c->get_name() == name) return c;
    return nullptr;
}

// "-0.5", "-3,1,0": a value, not an option.
bool numeric(const std::string& word) {
    return word.size() > 1 && (std::isdigit(static_cast<unsigned char>(word[1])) || word[1] == '.');
}

// The option a word names: "--set=x" names --set, "-j4" names -j.
std::string option_name(const std::string& word) {
    if (word.rfind("--", 0) == 0) return word.substr(0, word.find('='));
    return word.substr(0, 2);
}

}  // namespace

std::string cli_usage_problem(CLI::App& app, int argc, char** argv) {
    const std::string names = command_names(app);
    if (argc < 2) return "give a command (" + names + "); repose --help says what each does";
    const std::string first = argv[1];
    if (first == "-h" || first == "--help" || first == "--version") return "";
    if (first[0] == '-') return "unknown option " + first + " (before the command: only --help and --version)";
    CLI::App* cmd = subcommand_named(app, first);
    if (!cmd) return "unknown command " + first + " (the commands: " + names + "; repose --help)";
    std::string path = first;
    int k = 2;
    if (k < argc)
        if (CLI::App* sub = subcommand_named(*cmd, argv[k])) cmd = sub, path += std::string(" ") + argv[k++];
    // A command made of subcommands (repose theory) names them when none is given.
    const std::string subs = command_names(*cmd);
    const bool help = k < argc && (std::string(argv[k]) == "--help" || std::string(argv[k]) == "-h");
    if (path == first && !subs.empty() && !help && cmd->get_require_subcommand_min() > 0)
        return first + ": give one of its commands (" + subs + "); repose " + first + " --help says what each does";
    for (; k < argc; ++k) {
        const std::string word = argv[k];
        if (word == "--") break;
        if (word.size() < 2 || word[0] != '-' || numeric(word)) continue;
        const std::string name = option_name(word);
        if (!cmd->get_option_no_throw(name))
            return path + ": unknown option " + name + " (repose " + path + " --help lists its options)";
    }
    return "";
}

}  // namespace repose
