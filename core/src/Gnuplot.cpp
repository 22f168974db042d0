// gnuplot behind the reports' plots (see Gnuplot.hpp).
#include "packfoam/core/Gnuplot.hpp"

#include "packfoam/core/Executable.hpp"

#include <cstdlib>

namespace packfoam {

namespace fs = std::filesystem;

namespace {

std::string quoteShell(const fs::path& p)
{
    std::string out = "'";
    for (char c : p.string()) {
        if (c == '\'') out += "'\\''";
        else out += c;
    }
    return out + "'";
}

} // namespace

std::optional<std::string> plotWithGnuplot(const fs::path& dir, const std::string& script, const std::string& png)
{
    if (!findExecutable("gnuplot"))
        return "gnuplot is not on PATH: " + (dir / script).string() + " is written but no " + png +
               "; install it with 'apt-get install -y gnuplot-nox'.";
    std::error_code ec;
    fs::remove(dir / png, ec);
    const std::string log = "log.gnuplot." + fs::path(script).stem().string();
    const std::string cmd = "cd " + quoteShell(dir) + " && gnuplot " + quoteShell(script) + " > " + log + " 2>&1";
    const int rc = std::system(cmd.c_str());
    if (rc != 0 || !fs::is_regular_file(dir / png) || fs::file_size(dir / png) == 0)
        return "gnuplot failed on " + (dir / script).string() + "; see " + (dir / log).string();
    return std::nullopt;
}

} // namespace packfoam
