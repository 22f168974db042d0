// Writing a file so that a failed run never leaves half a file or destroys the
// previous result: write "<name>.tmp.<pid>" beside it, check the stream, then rename.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
#include <string_view>

namespace packfoam {

/// Creates the parent folders, calls write(stream) on a temporary file in binary mode and
/// renames it over `file` only if writing succeeded. Throws IoError naming the file; on any
/// exception (from write too) the temporary is removed and `file` is left as it was.
void writeFileAtomically(const std::filesystem::path& file,
                         const std::function<void(std::ostream&)>& write);

/// Convenience: atomically writes a string.
void writeTextFile(const std::filesystem::path& file, std::string_view text);

/// Reads a whole file; throws IoError naming it when it cannot be read.
std::string readTextFile(const std::filesystem::path& file);

} // namespace packfoam
