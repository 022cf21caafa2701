#include "snapshot_vtp.hpp"

#include "io/vtk_lock.hpp"

#include <algorithm>
#include <cmath>
#include <cctype>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <map>
#include <optional>

#include <vtkCellArray.h>
#include <vtkCommand.h>
#include <vtkDoubleArray.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeUInt32Array.h>
#include <vtkUnsignedLongLongArray.h>
#include <vtkErrorCode.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <sys/stat.h>

#include "atomic_file.hpp"

namespace repose {

namespace {

vtkSmartPointer<vtkDoubleArray> scalar_field(const char* name, double value) {
    auto a = vtkSmartPointer<vtkDoubleArray>::New();
    a->SetName(name);
    a->SetNumberOfComponents(1);
    a->InsertNextValue(value);
    return a;
}

// Collects VTK's error messages instead of letting them go to stderr.
class ErrorCatcher : public vtkCommand {
public:
    static ErrorCatcher* New() { return new ErrorCatcher; }
    void Execute(vtkObject*, unsigned long, void* data) override {
        if (data && message.empty()) message = static_cast<const char*>(data);
    }
    std::string message;
};

}  // namespace

void write_snapshot_vtp(const Snapshot& s, const std::string& path, VtpEncoding encoding,
                        const std::string& scene_hash) {
    std::lock_guard<std::mutex> vtk(vtk_mutex());
    const vtkIdType n = vtkIdType(s.size());
    vtkNew<vtkPoints> points;
    points->SetDataTypeToDouble();
    points->SetNumberOfPoints(n);
    vtkNew<vtkCellArray> verts;  // vertex cells: renderers (sphere mappers) need them
    verts->AllocateExact(n, n);
    vtkNew<vtkTypeUInt32Array> id;
    id->SetName("id");
    id->SetNumberOfValues(n);
    vtkNew<vtkDoubleArray> diameter;
    diameter->SetName("diameter");
    diameter->SetNumberOfValues(n);
    vtkNew<vtkDoubleArray> velocity;
    velocity->SetName("velocity");
    velocity->SetNumberOfComponents(3);
    velocity->SetNumberOfTuples(n);
    for (vtkIdType i = 0; i < n; ++i) {
        const Vec3 p = s.position_m[i], v = s.velocity_m_s[i];
        points->SetPoint(i, p.x, p.y, p.z);
        verts->InsertNextCell(1, &i);
        id->SetValue(i, s.id[i]);
        diameter->SetValue(i, s.diameter_m[i]);
        double vv[3] = {v.x, v.y, v.z};
        velocity->SetTypedTuple(i, vv);
    }
    vtkNew<vtkPolyData> poly;
    poly->SetPoints(points);
    poly->SetVerts(verts);
    poly->GetPointData()->AddArray(id);
    poly->GetPointData()->AddArray(diameter);
    poly->GetPointData()->AddArray(velocity);
    vtkFieldData* fd = poly->GetFieldData();
    fd->AddArray(scalar_field("time_s", s.time_s));
    fd->AddArray(scalar_field("drum_radius_m", s.drum_radius_m));
    fd->AddArray(scalar_field("drum_length_m", s.drum_length_m));
    fd->AddArray(scalar_field("drum_angle_rad", s.drum_angle_rad));
    fd->AddArray(scalar_field("omega_rad_s", s.omega_rad_s));
    vtkNew<vtkDoubleArray> g;
    g->SetName("gravity_m_s2");
    g->SetNumberOfComponents(3);
    double gv[3] = {s.gravity_m_s2.x, s.gravity_m_s2.y, s.gravity_m_s2.z};
    g->InsertNextTypedTuple(gv);
    fd->AddArray(g);
    vtkNew<vtkUnsignedLongLongArray> step;
    step->SetName("step");
    step->InsertNextValue(s.step);
    fd->AddArray(step);
    vtkNew<vtkStringArray> phase;
    phase->SetName("phase");
    phase->InsertNextValue(s.phase);
    fd->AddArray(phase);
    if (!scene_hash.empty() || !s.scene_hash.empty()) {
        vtkNew<vtkStringArray> hash;
        hash->SetName("scene_hash");
        hash->InsertNextValue(scene_hash.empty() ? s.scene_hash : scene_hash);
        fd->AddArray(hash);
    }

    const std::string tmp = temporary_path_for(path);
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    using E = VtpEncoding;
    if (encoding == E::ascii)
        writer->SetDataModeToAscii();
    else if (encoding == E::inline_base64 || encoding == E::inline_base64_zlib)
        writer->SetDataModeToBinary();
    else
        writer->SetDataModeToAppended();
    writer->SetEncodeAppendedData(encoding == E::appended_base64 || encoding == E::appended_base64_zlib);
    if (encoding == E::appended_raw || encoding == E::appended_base64 || encoding == E::inline_base64 ||
        encoding == E::ascii)
        writer->SetCompressorTypeToNone();
    else
        writer->SetCompressorTypeToZLib();
    vtkNew<ErrorCatcher> errors;
    writer->AddObserver(vtkCommand::ErrorEvent, errors);
    if (writer->Write() != 1 || !errors->message.empty()) {
        std::remove(tmp.c_str());
        throw std::runtime_error(path + ": cannot write snapshot" +
                                 (errors->message.empty() ? std::string() : " (" + errors->message + ")"));
    }
    commit_temporary(tmp, path);
}

namespace {

// VTK 9.1's XML reader trusts the <VTKFile> element: an unknown version, for one, crashes it
// (found by fuzzing). The element's attributes are checked here before VTK sees the file.
// The value of attribute `name` in an XML start tag; "\x01" (allowed nowhere) when its
// closing quote is missing.
std::optional<std::string> attribute_of(const std::string& element, const char* name) {
    const std::string key = std::string(" ") + name + "=\"";
    const auto at = element.find(key);
    if (at == std::string::npos) return std::nullopt;
    const auto close = element.find('"', at + key.size());
    if (close == std::string::npos) return std::string("\x01");
    return element.substr(at + key.size(), close - at - key.size());
}

// The first `bytes` bytes that the base64 text at file[at] encodes.
std::string base64_prefix(const std::string& file, std::size_t at, std::size_t bytes, const std::string& path) {
    auto value = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::string out;
    out.reserve(bytes + 2);
    for (std::size_t i = at; out.size() < bytes; i += 4) {
        if (i > file.size() || file.size() - i < 4) throw std::runtime_error(path + ": appended base64 data cut short");
        int v[4];
        int valid = 0;
        for (int k = 0; k < 4; ++k) {
            v[k] = value(file[i + std::size_t(k)]);
            if (v[k] < 0 && !(file[i + std::size_t(k)] == '=' && k >= 2))
                throw std::runtime_error(
                    path + ": appended data is not base64 text (a '" +
                    std::string(1, std::isprint(static_cast<unsigned char>(file[i + std::size_t(k)]))
                                       ? file[i + std::size_t(k)]
                                       : '?') +
                    "' in it)");
            if (v[k] >= 0 && valid == k) ++valid;
        }
        const std::uint32_t n = std::uint32_t(std::max(v[0], 0)) << 18 | std::uint32_t(std::max(v[1], 0)) << 12 |
                                std::uint32_t(std::max(v[2], 0)) << 6 | std::uint32_t(std::max(v[3], 0));
        const char group[3] = {char(n >> 16), char(n >> 8 & 0xff), char(n & 0xff)};
        out.append(group, std::size_t(valid - 1));
        if (valid < 4 && out.size() < bytes)
            throw std::runtime_error(path + ": appended base64 data ends before its header does");
    }
    out.resize(bytes);
    return out;
}

void check_vtk_header(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    const std::string file((std::istreambuf_iterator<char>(in)), {});
    const std::string head = file.substr(0, 4096);
    const auto start = head.find("<VTKFile");
    const auto end = start == std::string::npos ? std::string::npos : head.find('>', start);
    if (end == std::string::npos)
        throw std::runtime_error(path + ": not a VTK XML file (no <VTKFile ...> element at its start)");
    const std::string tag = head.substr(start, end - start);
    auto attribute = [&](const char* name) { return attribute_of(tag, name); };
    auto require = [&](const char* name, std::initializer_list<const char*> allowed, bool needed) {
        const auto value = attribute(name);
        if (!value) {
            if (needed) throw std::runtime_error(path + ": the <VTKFile> element has no " + name + " attribute");
            return;
        }
        for (const char* a : allowed)
            if (*value == a) return;
        throw std::runtime_error(path + ": <VTKFile " + name + "=\"" + *value + "\"> is not supported");
    };
    require("type", {"PolyData"}, true);
    require("version", {"0.1", "1.0", "2.0", "2.1", "2.2"}, true);
    require("byte_order", {"LittleEndian", "BigEndian"}, true);
    require("header_type", {"UInt32", "UInt64"}, false);
    require("compressor", {"vtkZLibDataCompressor", "vtkLZ4DataCompressor", "vtkLZMADataCompressor"}, false);

    // Every <DataArray> must name a type VTK knows: an unknown one makes the reader
    // dereference a null array (found by fuzzing). The XML part ends where appended raw
    // data begins.
    const auto appended = file.find("<AppendedData");
    const std::string xml = file.substr(0, appended);
    // Appended binary blocks: the sizes in their headers must fit the file, or VTK
    // allocates and inflates whatever they claim (gigabytes; found by fuzzing).
    std::size_t data_start = std::string::npos;
    bool base64 = false;  // VTK's default: appended data as base64 text, each array one or two runs of it
    if (appended != std::string::npos) {
        const auto tag_end = file.find('>', appended);
        if (tag_end == std::string::npos) throw std::runtime_error(path + ": <AppendedData> element is not closed");
        const std::string encoding =
            attribute_of(file.substr(appended, tag_end - appended), "encoding").value_or("raw");
        if (encoding != "raw" && encoding != "base64")
            throw std::runtime_error(path + ": <AppendedData encoding=\"" + encoding.substr(0, 40) +
                                     "\"> is not supported (raw or base64)");
        base64 = encoding == "base64";
        // VTK takes the first character after the tag's blanks as the '_' marker, whatever it is,
        // and reads the data from the next one: so must this check (found by fuzzing: another
        // element there made VTK read its text as a table of 1.9e9 blocks).
        std::size_t marker = tag_end + 1;
        while (marker < file.size() && std::strchr(" \t\n\r", file[marker]) && file[marker] != '\0') ++marker;
        if (marker >= file.size() || file[marker] != '_')
            throw std::runtime_error(path + ": <AppendedData> is not followed by its '_' marker");
        data_start = marker + 1;
    }
    const bool wide = attribute("header_type").value_or("UInt32") == "UInt64";
    const bool compressed = attribute("compressor").has_value();
    const std::size_t word = wide ? 8 : 4;
    // Where `bytes` stored bytes end, from `at`: base64 text takes 4 characters per 3 bytes.
    auto stored_length = [&](std::uint64_t bytes, bool b64) -> std::uint64_t {
        return b64 ? (bytes + 2) / 3 * 4 : bytes;
    };
    // `count` header words at `at` (a run of base64 text decodes from its start).
    auto header_words = [&](std::size_t at, std::size_t count, bool b64) -> std::vector<std::uint64_t> {
        const std::string bytes = b64 ? base64_prefix(file, at, count * word, path) : [&] {
            if (at > file.size() || count * word > file.size() - at)
                throw std::runtime_error(path + ": appended data cut short");
            return file.substr(at, count * word);
        }();
        std::vector<std::uint64_t> words(count, 0);
        for (std::size_t k = 0; k < count; ++k)
            std::memcpy(&words[k], bytes.data() + k * word, word);  // little-endian files
        return words;
    };
    // The block at `at` (appended data, raw or base64, or an inline binary element's base64
    // text): its header must fit the file, and what it inflates to must be what it can hold.
    auto check_block = [&](std::size_t at, bool b64, bool may_be_empty) -> std::uint64_t {
        if (at >= file.size()) throw std::runtime_error(path + ": an array's data lies beyond the file");
        if (!compressed) {
            const auto bytes = header_words(at, 1, b64)[0];
            if (bytes > file.size() || at + stored_length(word + bytes, b64) > file.size())
                throw std::runtime_error(path + ": an appended array runs past the end of the file");
            return bytes;
        }
        const auto head = header_words(at, 3, b64);
        const auto blocks = head[0], block_size = head[1], last = head[2];
        if (blocks > file.size() / word)
            throw std::runtime_error(path + ": an appended array claims " + std::to_string(blocks) + " blocks");
        // VTK writes 32 KiB blocks; a block table that VTK would index past, or blocks of
        // hundreds of megabytes, are refused (found by fuzzing).
        if (block_size == 0 || block_size > (1u << 24) || last > block_size)
            throw std::runtime_error(path + ": an appended array has a block size of " + std::to_string(block_size) +
                                     " bytes");
        if (blocks == 0 && !may_be_empty)
            throw std::runtime_error(path + ": an appended array that should hold data has no blocks");
        const auto table = header_words(at, std::size_t(3 + blocks), b64);
        std::uint64_t stored = 0;
        for (std::uint64_t b = 0; b < blocks; ++b) {
            const auto size = table[std::size_t(3 + b)];
            if (size > block_size + block_size / 100 + 64)  // compressors never grow a block by more
                throw std::runtime_error(path + ": an appended block claims " + std::to_string(size) +
                                         " compressed bytes");
            stored += size;
        }
        const std::uint64_t end = at + stored_length((3 + blocks) * word, b64) + stored_length(stored, b64);
        if (end > file.size()) throw std::runtime_error(path + ": an appended array runs past the end of the file");
        const std::uint64_t inflated = blocks ? (blocks - 1) * block_size + (last ? last : block_size) : 0;
        // zlib never inflates beyond 1032:1 (LZ4 255:1); LZMA can go further.
        const std::uint64_t ratio =
            attribute("compressor") == std::optional<std::string>("vtkLZMADataCompressor") ? 100000 : 1032;
        if (inflated > ratio * stored + 64 || block_size > (1u << 30))
            throw std::runtime_error(path + ": an appended array claims " + std::to_string(inflated) + " bytes from " +
                                     std::to_string(stored) + " compressed ones");
        return inflated;
    };
    // Only the elements of a PolyData file: VTK turns any element inside <FieldData> into an
    // array and dereferences what it could not create (found by fuzzing: "<DataAr ...>").
    // In the same pass every array's type is checked, and an appended array's stored size must
    // be what its element and its section declare (tuples x components x type size): VTK reads
    // past block tables that disagree (found by fuzzing).
    static const char* const elements[] = {
        "?xml",  "VTKFile", "PolyData", "FieldData", "Piece", "PointData",      "CellData", "Points",      "Verts",
        "Lines", "Strips",  "Polys",    "DataArray", "Array", "InformationKey", "Value",    "AppendedData"};
    // Not "IdType": VTK's writer stores id arrays as Int64, and its 9.1 reader dereferences a
    // null array for an IdType array in <FieldData> (found by fuzzing).
    static const std::pair<const char*, int> types[] = {
        {"Int8", 1},   {"UInt8", 1},   {"Char", 1},  {"UChar", 1},  {"Int16", 2},   {"UInt16", 2}, {"Int32", 4},
        {"UInt32", 4}, {"Float32", 4}, {"Int64", 8}, {"UInt64", 8}, {"Float64", 8}, {"String", 0}, {"Bit", 0}};
    auto count_of = [&](const std::string& element, const char* name, long long fallback) -> long long {
        const auto v = attribute_of(element, name);
        if (!v) return fallback;
        char* stop = nullptr;
        const long long n = std::strtoll(v->c_str(), &stop, 10);
        // Digits, perhaps padded with spaces as VTK writes them.
        while (stop && *stop == ' ') ++stop;
        if (v->empty() || !stop || *stop != '\0' || n < 0 || n > (1ll << 40))
            throw std::runtime_error(path + ": " + name + "=\"" + v->substr(0, 40) + "\" is not a count");
        return n;
    };
    std::string section;
    std::map<std::string, long long> piece;       // NumberOfPoints, NumberOfVerts, ... of this piece
    std::map<std::string, long long> all_pieces;  // and summed over the pieces so far
    for (std::size_t lt = xml.find('<'); lt != std::string::npos; lt = xml.find('<', lt + 1)) {
        std::size_t b = lt + 1;
        const bool closing = b < xml.size() && xml[b] == '/';
        if (closing) ++b;
        std::size_t e = b;
        while (e < xml.size() && !std::isspace(static_cast<unsigned char>(xml[e])) && xml[e] != '>' && xml[e] != '/')
            ++e;
        const std::string name = xml.substr(b, e - b);
        if (name.rfind("!--", 0) == 0) continue;
        if (std::none_of(std::begin(elements), std::end(elements), [&](const char* k) { return name == k; }))
            throw std::runtime_error(path + ": unexpected XML element <" + name.substr(0, 40) +
                                     "> in a PolyData snapshot");
        const auto close = xml.find('>', lt);
        const std::string element = xml.substr(lt, close == std::string::npos ? std::string::npos : close - lt);
        if (name != "DataArray" && name != "Array") {
            if (closing) {
                if (name == section) section.clear();
            } else if (name == "Piece") {
                // A declared count the file cannot hold makes VTK allocate it (1e9 points: 24 GB)
                // before it finds the values missing: 24 bytes a point from at least 6 ASCII
                // characters, or from 1/1032 of a byte of zlib stream; a cell needs an offset, 4
                // bytes at least. VTK allocates the sum over all pieces at once, so the bound is
                // on the sum.
                for (const char* k :
                     {"NumberOfPoints", "NumberOfVerts", "NumberOfLines", "NumberOfStrips", "NumberOfPolys"}) {
                    piece[k] = count_of(element, k, 0);
                    all_pieces[k] += piece[k];
                    const std::uint64_t bytes_each = std::string(k) == "NumberOfPoints" ? 24 : 4;
                    const std::uint64_t most = (compressed ? 1032 : 4) * std::uint64_t(file.size()) / bytes_each + 4096;
                    if (std::uint64_t(all_pieces[k]) > most)
                        throw std::runtime_error(path + ": <Piece " + k + "=\"" + std::to_string(piece[k]) + "\"> (" +
                                                 std::to_string(all_pieces[k]) +
                                                 " in all pieces so far) is more than a file of " +
                                                 std::to_string(file.size()) + " bytes can hold");
                }
            } else if (name == "FieldData" || name == "PointData" || name == "CellData" || name == "Points" ||
                       name == "Verts" || name == "Lines" || name == "Strips" || name == "Polys") {
                section = name;
            }
            continue;
        }
        if (closing) continue;
        // How many values VTK will allocate for it, before it reads any: tuples (from its section
        // or, in field data, its own NumberOfTuples) x components. The checks below hold that to
        // what the file stores; a self-closing ASCII element stores nothing (found by fuzzing:
        // NumberOfComponents="50000000" on two points is 800 MB).
        const long long components = count_of(element, "NumberOfComponents", 1);
        if (components < 1 || components > 4096)
            throw std::runtime_error(path + ": array \"" + attribute_of(element, "Name").value_or("").substr(0, 40) +
                                     "\" has NumberOfComponents=\"" + std::to_string(components) +
                                     "\", expected 1 to 4096");
        const std::string array_name = attribute_of(element, "Name").value_or("");
        const bool cell_section = section == "Verts" || section == "Lines" || section == "Strips" || section == "Polys";
        long long tuples = -1;
        if (section == "FieldData") tuples = count_of(element, "NumberOfTuples", -1);
        if (section == "PointData" || section == "Points") tuples = piece["NumberOfPoints"];
        if (section == "CellData")
            tuples = piece["NumberOfVerts"] + piece["NumberOfLines"] + piece["NumberOfStrips"] + piece["NumberOfPolys"];
        if (cell_section && array_name == "offsets") tuples = piece["NumberOf" + section];
        const long long values = tuples < 0 ? 0 : tuples * components;  // at most 2^42 x 4096
        const auto type = attribute_of(element, "type");
        if (!type) throw std::runtime_error(path + ": an array element has no type attribute");
        const auto known =
            std::find_if(std::begin(types), std::end(types), [&](const auto& t) { return *type == t.first; });
        if (known == std::end(types))
            throw std::runtime_error(path + ": a <DataArray> element has type=\"" + type->substr(0, 40) +
                                     "\", which is not a VTK data type this reader takes");
        // VTK's writer always names the format; VTK's reader takes an element without one (or
        // with another word) as appended data at whatever offset it can parse, and allocates
        // what the bytes there claim (found by fuzzing).
        const std::string format = attribute_of(element, "format").value_or("");
        if (format != "ascii" && format != "binary" && format != "appended")
            throw std::runtime_error(path + ": array \"" + attribute_of(element, "Name").value_or("").substr(0, 40) +
                                     "\" has format=\"" + format.substr(0, 40) +
                                     "\", expected ascii, binary or appended");
        if (format == "ascii") {
            // VTK reads the values an element holds and pads or drops the rest silently: the
            // count must be what the element declares.
            long long held = 0;
            bool in_token = false;
            const bool self_closing = close == std::string::npos || element.back() == '/';
            for (std::size_t k = close + 1; !self_closing && k < xml.size() && xml[k] != '<'; ++k) {
                const bool space = std::isspace(static_cast<unsigned char>(xml[k]));
                if (!space && !in_token) ++held;
                in_token = !space;
            }
            // A string array's values are character codes, one string per run; a count of them
            // cannot be checked, but it cannot exceed the characters the element holds.
            if (tuples >= 0 && (known->second > 0 ? held != values : values > held))
                throw std::runtime_error(path + ": ASCII array \"" + array_name.substr(0, 40) + "\" holds " +
                                         std::to_string(held) + " values, its element declares " +
                                         std::to_string(values));
            continue;
        }
        // Where its data begins: at its offset into <AppendedData>, or (inline binary) in the
        // element's own text, always base64.
        std::size_t data_at = 0;
        bool b64 = true;
        if (format == "appended") {
            const auto o = attribute_of(element, "offset");
            if (!o) throw std::runtime_error(path + ": an appended <DataArray> has no offset");
            char* stop = nullptr;
            const unsigned long long offset = std::strtoull(o->c_str(), &stop, 10);
            while (stop && *stop == ' ') ++stop;
            if (o->empty() || !stop || *stop != '\0')
                throw std::runtime_error(path + ": an appended <DataArray> has a bad offset");
            if (data_start == std::string::npos)
                throw std::runtime_error(path + ": an array is appended but there is no <AppendedData>");
            if (offset >= file.size())
                throw std::runtime_error(path + ": an appended array's offset lies beyond the file");
            data_at = data_start + std::size_t(offset);
            b64 = base64;
        } else {  // binary
            if (close == std::string::npos || element.back() == '/')
                throw std::runtime_error(path + ": a binary <DataArray> holds no data");
            data_at = close + 1;
            while (data_at < xml.size() && std::isspace(static_cast<unsigned char>(xml[data_at]))) ++data_at;
        }
        // What the array must hold, where that is known.
        const bool cells_empty = cell_section && piece["NumberOf" + section] == 0;
        const std::uint64_t stored = check_block(data_at, b64, tuples == 0 || cells_empty);
        if (known->second > 0 && tuples >= 0 && stored != std::uint64_t(values * known->second))
            throw std::runtime_error(path + ": array \"" + array_name.substr(0, 40) + "\" holds " +
                                     std::to_string(stored) + " bytes, its element declares " +
                                     std::to_string(values * known->second));
        // Strings have no fixed size: each stored byte (its terminator) ends at most one; a byte
        // holds 8 bits.
        const std::uint64_t most_values = *type == "Bit" ? 8 * stored + 8 : stored + 1;
        if (known->second == 0 && std::uint64_t(values) > most_values)
            throw std::runtime_error(path + ": array \"" + array_name.substr(0, 40) + "\" declares " +
                                     std::to_string(values) + " values in " + std::to_string(stored) + " bytes");
    }
}

}  // namespace

namespace {

// The file as VTK reads it, refused with the reason where VTK fails or would crash.
vtkSmartPointer<vtkPolyData> read_poly_data(const std::string& path) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) throw std::runtime_error(path + ": no such snapshot file");
    if (!S_ISREG(st.st_mode)) throw std::runtime_error(path + ": not a regular file");
    // 2 GiB is about 30 million grains in repose's own format: far past what it runs.
    if (std::uint64_t(st.st_size) > (std::uint64_t(2) << 30))
        throw std::runtime_error(path + ": " + std::to_string(st.st_size >> 20) +
                                 " MiB, more than the 2048 MiB a snapshot may be");
    check_vtk_header(path);
    vtkNew<vtkXMLPolyDataReader> reader;
    vtkNew<ErrorCatcher> errors;
    reader->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->GetExecutive()->AddObserver(vtkCommand::ErrorEvent, errors);
    reader->SetFileName(path.c_str());
    reader->Update();
    vtkSmartPointer<vtkPolyData> poly = reader->GetOutput();
    if (!errors->message.empty() || !poly || reader->GetErrorCode() != 0) {
        // VTK's message is "ERROR: In file, line N\nclass (address): reason\n\n": keep the reason.
        std::string why = errors->message;
        while (!why.empty() && (why.back() == '\n' || why.back() == ' ')) why.pop_back();
        const auto nl = why.find_last_of('\n');
        if (nl != std::string::npos) why = why.substr(nl + 1);
        const auto colon = why.find("): ");
        if (colon != std::string::npos) why = why.substr(colon + 3);
        if (why.empty() && reader->GetErrorCode() != 0)
            why = std::string(vtkErrorCode::GetStringFromErrorCode(reader->GetErrorCode())) +
                  ": an array is shorter than its declared size, or the file is cut short";
        throw std::runtime_error(path + ": not a readable VTK XML PolyData snapshot" +
                                 (why.empty() ? std::string() : " (" + why + ")"));
    }
    return poly;
}

// The field data that describe the drum and the moment (refused where they cannot be a run's).
void read_field_data(vtkPolyData* poly, const std::string& path, Snapshot& s) {
    auto need_field = [&](const char* name, int components) -> vtkDataArray* {
        vtkDataArray* a = poly->GetFieldData()->GetArray(name);
        if (!a || a->GetNumberOfTuples() < 1 || a->GetNumberOfComponents() != components)
            throw std::runtime_error(path + ": snapshot has no field data \"" + name + "\" (" +
                                     std::to_string(components) + " component" + (components > 1 ? "s" : "") + ")");
        return a;
    };
    s.time_s = need_field("time_s", 1)->GetTuple1(0);
    s.drum_radius_m = need_field("drum_radius_m", 1)->GetTuple1(0);
    s.drum_length_m = need_field("drum_length_m", 1)->GetTuple1(0);
    s.drum_angle_rad = need_field("drum_angle_rad", 1)->GetTuple1(0);
    s.omega_rad_s = need_field("omega_rad_s", 1)->GetTuple1(0);
    double* g = need_field("gravity_m_s2", 3)->GetTuple3(0);
    s.gravity_m_s2 = {g[0], g[1], g[2]};
    if (auto* step = poly->GetFieldData()->GetArray("step"))
        if (step->GetNumberOfTuples() > 0 && step->GetNumberOfComponents() > 0)
            s.step = std::uint64_t(step->GetTuple1(0));
    if (auto* phase = vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray("phase")))
        if (phase->GetNumberOfValues() > 0) s.phase = phase->GetValue(0);
    if (auto* hash = vtkStringArray::SafeDownCast(poly->GetFieldData()->GetAbstractArray("scene_hash")))
        if (hash->GetNumberOfValues() > 0) s.scene_hash = hash->GetValue(0);
    // A drum from a micrometre to a kilometre: outside that, the numbers are damage, not a drum.
    auto drum_size = [](double v) { return v >= 1e-6 && v <= 1e3; };
    if (!drum_size(s.drum_radius_m) || !drum_size(s.drum_length_m))
        throw std::runtime_error(path + ": field data drum_radius_m = " + std::to_string(s.drum_radius_m) +
                                 ", drum_length_m = " + std::to_string(s.drum_length_m) +
                                 ": expected lengths between 1e-6 and 1e3 m");
    if (!std::isfinite(s.time_s) || !std::isfinite(s.drum_angle_rad) || !std::isfinite(s.omega_rad_s))
        throw std::runtime_error(path + ": field data time_s, drum_angle_rad and omega_rad_s must be finite");
}

}  // namespace

Snapshot read_snapshot_vtp(const std::string& path) {
    std::lock_guard<std::mutex> vtk(vtk_mutex());
    const vtkSmartPointer<vtkPolyData> poly = read_poly_data(path);
    const vtkIdType n = poly->GetNumberOfPoints();
    auto need_points = [&](const char* name, int components) -> vtkDataArray* {
        vtkDataArray* a = poly->GetPointData()->GetArray(name);
        if (!a) throw std::runtime_error(path + ": snapshot has no point array \"" + name + "\"");
        if (a->GetNumberOfComponents() != components)
            throw std::runtime_error(path + ": point array \"" + name + "\" has " +
                                     std::to_string(a->GetNumberOfComponents()) + " components, expected " +
                                     std::to_string(components));
        if (a->GetNumberOfTuples() != n)
            throw std::runtime_error(path + ": point array \"" + name + "\" has " +
                                     std::to_string(a->GetNumberOfTuples()) + " values for " + std::to_string(n) +
                                     " points");
        return a;
    };
    vtkDataArray* id = need_points("id", 1);
    // LIGGGHTS' and LAMMPS' VTK dumps name the size "radius"; repose writes "diameter".
    const bool by_radius = !poly->GetPointData()->GetArray("diameter") && poly->GetPointData()->GetArray("radius");
    vtkDataArray* diameter = need_points(by_radius ? "radius" : "diameter", 1);
    const double diameter_per_value = by_radius ? 2.0 : 1.0;
    vtkDataArray* velocity = need_points("velocity", 3);
    Snapshot s;
    read_field_data(poly, path, s);
    s.id.resize(n);
    s.position_m.resize(n);
    s.velocity_m_s.resize(n);
    s.diameter_m.resize(n);
    for (vtkIdType i = 0; i < n; ++i) {
        double p[3];
        poly->GetPoint(i, p);
        s.position_m[i] = {p[0], p[1], p[2]};
        double* v = velocity->GetTuple3(i);
        s.velocity_m_s[i] = {v[0], v[1], v[2]};
        s.diameter_m[i] = diameter_per_value * diameter->GetTuple1(i);
        s.id[i] = std::uint32_t(id->GetTuple1(i));
        if (!(s.diameter_m[i] > 0) || !(s.diameter_m[i] < 2 * s.drum_radius_m))
            throw std::runtime_error(path + ": grain " + std::to_string(i) + " has diameter " +
                                     std::to_string(s.diameter_m[i]) +
                                     ", expected > 0 and less than the drum's diameter");
        // Inside the drum, give or take a diameter (a grain pressed into the wall).
        const Vec3 at = s.position_m[i], u = s.velocity_m_s[i];
        const double slack = s.diameter_m[i];
        if (!std::isfinite(at.x + at.y + at.z + u.x + u.y + u.z) || std::hypot(at.x, at.y) > s.drum_radius_m + slack ||
            at.z < -slack || at.z > s.drum_length_m + slack)
            throw std::runtime_error(
                path + ": grain " + std::to_string(i) + " at (" + std::to_string(at.x) + ", " + std::to_string(at.y) +
                ", " + std::to_string(at.z) + ") m lies outside the drum (R = " + std::to_string(s.drum_radius_m) +
                " m, L = " + std::to_string(s.drum_length_m) + " m), or moves at a non-finite speed");
    }
    return s;
}

void check_same_series(const Snapshot& first, const Snapshot& s, const std::string& first_path,
                       const std::string& path) {
    if (s.drum_radius_m != first.drum_radius_m || s.drum_length_m != first.drum_length_m || s.size() != first.size())
        throw std::runtime_error(
            path + ": not of the same run as " + first_path + " (R = " + std::to_string(s.drum_radius_m) +
            " m, L = " + std::to_string(s.drum_length_m) + " m, " + std::to_string(s.size()) +
            " grains against R = " + std::to_string(first.drum_radius_m) +
            " m, L = " + std::to_string(first.drum_length_m) + " m, " + std::to_string(first.size()) + " grains)");
}

void write_pvd(const std::string& path, const std::vector<std::pair<double, std::string>>& entries) {
    std::ostringstream out;
    out.precision(17);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const auto& [t, file] : entries)
        out << "    <DataSet timestep=\"" << t << "\" part=\"0\" file=\"" << file << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    write_file_atomic(path, out.str());
}

namespace {
// The value of attribute `name` in an XML start tag, or nullopt.
std::optional<std::string> xml_attribute(const std::string& tag, const std::string& name) {
    for (std::size_t at = tag.find(name + "="); at != std::string::npos; at = tag.find(name + "=", at + 1)) {
        if (at > 0 && !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
        const std::size_t open = at + name.size() + 1;
        if (open >= tag.size() || (tag[open] != '"' && tag[open] != '\'')) continue;
        const std::size_t close = tag.find(tag[open], open + 1);
        if (close == std::string::npos) return std::nullopt;
        return tag.substr(open + 1, close - open - 1);
    }
    return std::nullopt;
}
}  // namespace

std::vector<std::pair<double, std::string>> read_pvd(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw std::runtime_error(path + ": not a readable file");
    const std::string text((std::istreambuf_iterator<char>(in)), {});
    std::vector<std::pair<double, std::string>> out;
    for (std::size_t at = text.find("<DataSet"); at != std::string::npos; at = text.find("<DataSet", at + 1)) {
        const std::size_t end = text.find('>', at);
        if (end == std::string::npos) throw std::runtime_error(path + ": a DataSet element is cut short");
        const std::string tag = text.substr(at, end - at);
        const auto t = xml_attribute(tag, "timestep"), file = xml_attribute(tag, "file");
        if (!t || !file) throw std::runtime_error(path + ": a DataSet without timestep or file");
        char* stop = nullptr;
        const double time_s = std::strtod(t->c_str(), &stop);
        if (t->empty() || *stop != '\0' || !std::isfinite(time_s))
            throw std::runtime_error(path + ": DataSet timestep \"" + *t + "\" is not a number");
        out.emplace_back(time_s, *file);
    }
    return out;
}

}  // namespace repose
