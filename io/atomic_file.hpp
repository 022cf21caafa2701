// Every output is written to a temporary file beside its target and renamed into place,
// so a reader never sees a half-written file.
#pragma once
#include <string>

namespace repose {

void write_file_atomic(const std::string& path, const std::string& contents);
std::string temporary_path_for(const std::string& path);                       // same directory, unique suffix
void commit_temporary(const std::string& temporary, const std::string& path);  // rename, or throw

}  // namespace repose
