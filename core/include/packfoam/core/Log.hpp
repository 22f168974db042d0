// Console output: information to stdout, warnings to stderr, one line each, and a
// Progress meter for long loops (a line every few seconds with the time left).
#pragma once

#include <chrono>
#include <cstdint>
#include <string>
#include <string_view>

namespace packfoam {

/// A line of information on stdout (suppressed by setQuiet(true)).
void info(std::string_view line);
/// "Warning: <line>" on stderr.
void warning(std::string_view line);
void setQuiet(bool quiet);

/// Progress of a loop of known length: report(done) prints "<label>: done/total (p %),
/// <rate>/s, <t> s left" at most every `interval` seconds; finish() prints the total time.
class Progress {
public:
    Progress(std::string label, std::uint64_t total, double intervalSeconds = 2.0);
    void report(std::uint64_t done, std::string_view extra = {});
    void finish(std::string_view extra = {});
    double elapsedSeconds() const;

private:
    using Clock = std::chrono::steady_clock;
    std::string label_;
    std::uint64_t total_;
    double interval_;
    Clock::time_point start_;
    Clock::time_point last_;
};

/// Formats a double with `digits` significant digits (printf %.Ng).
std::string formatNumber(double value, int digits = 6);

} // namespace packfoam
