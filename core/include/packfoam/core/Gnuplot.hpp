// Running gnuplot on a script written beside its data: the one way every report makes its PNGs.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

namespace packfoam {

/// Runs gnuplot on `dir/script` inside `dir` (its output to dir/log.gnuplot.<script's stem>), after
/// removing an earlier `dir/png`. nullopt when the PNG was made; otherwise why not, in one line:
/// gnuplot is not on PATH (with the package to install), or it failed (with where its log is).
std::optional<std::string> plotWithGnuplot(const std::filesystem::path& dir, const std::string& script,
                                           const std::string& png);

} // namespace packfoam
