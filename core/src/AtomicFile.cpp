// Atomic writes: temporary file beside the target, checked stream, rename.
#include "packfoam/core/AtomicFile.hpp"

#include "packfoam/core/Error.hpp"

#include <fstream>
#include <sstream>
#include <system_error>
#include <unistd.h>

namespace packfoam {

void writeFileAtomically(const std::filesystem::path& file,
                         const std::function<void(std::ostream&)>& write)
{
    namespace fs = std::filesystem;
    std::error_code ec;
    if (file.has_parent_path()) {
        fs::create_directories(file.parent_path(), ec);
        if (ec) throw IoError(file.parent_path().string() + ": cannot create folder: " + ec.message());
    }
    const fs::path tmp = file.string() + ".tmp." + std::to_string(::getpid());
    try {
        {
            std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
            if (!out) throw IoError(tmp.string() + ": cannot open for writing");
            write(out);
            out.flush();
            if (!out) throw IoError(file.string() + ": write failed (disk full?)");
        }
        fs::rename(tmp, file, ec);
        if (ec) throw IoError(file.string() + ": cannot replace: " + ec.message());
    } catch (...) {
        fs::remove(tmp, ec);
        throw;
    }
}

void writeTextFile(const std::filesystem::path& file, std::string_view text)
{
    writeFileAtomically(file, [&](std::ostream& out) { out.write(text.data(), static_cast<std::streamsize>(text.size())); });
}

std::string readTextFile(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    if (!in) throw IoError(file.string() + ": cannot open for reading");
    std::ostringstream s;
    s << in.rdbuf();
    if (in.bad()) throw IoError(file.string() + ": read failed");
    return s.str();
}

} // namespace packfoam
