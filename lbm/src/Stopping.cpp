// The stopping rules of a steady run (Stopping.hpp).
#include "packfoam/lbm/Stopping.hpp"

#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <limits>

namespace packfoam::lbm {

ConvergenceMonitor::ConvergenceMonitor(StoppingRule rule, double tolerance, double noiseFloor)
    : rule_(rule), tolerance_(tolerance), noiseFloor_(noiseFloor)
{
}

StopCheck ConvergenceMonitor::add(double k)
{
    constexpr double nan = std::numeric_limits<double>::quiet_NaN();
    std::rotate(k_.begin(), k_.begin() + 1, k_.end());
    k_.back() = k;
    count_ = std::min(count_ + 1, k_.size());
    StopCheck c;
    c.relativeChange = count_ >= 2 ? std::abs(k_[4] - k_[3]) / std::abs(k) : nan;
    c.rate = nan;
    c.estimatedError = c.relativeChange;
    if (rule_ == StoppingRule::Change) {
        c.converged = c.relativeChange < tolerance_;
        return c;
    }
    if (c.relativeChange <= noiseFloor_) { // k no longer moves beyond its rounding
        c.converged = true;
        return c;
    }
    c.estimatedError = nan;
    if (count_ < k_.size()) return c;
    const double d0 = k_[1] - k_[0], d1 = k_[2] - k_[1], d2 = k_[3] - k_[2], d3 = k_[4] - k_[3];
    const double r0 = d1 / d0, r1 = d2 / d1, r2 = d3 / d2;
    const double high = std::max({r0, r1, r2});
    // All three ratios positive (no oscillation), no faster than maxRate, the last two agreeing
    // to a tenth of 1 - r (one mode dominating), the ratio's growth not speeding up (a slower
    // mode emerging from under a faster one), and no ratio falling by more than a fifth (decay
    // faster than geometric: a wave or a mode of the other sign cancelling the change for a
    // check or two, as the last pressure waves of a 96^3 pack did at tolerance 1e-5); NaN ratios
    // (a zero change) fail every comparison.
    if (!(r0 > 0 && r1 > 0 && r2 > 0 && high <= maxRate && std::abs(r2 - r1) <= 0.1 * (1 - high) &&
          r2 - r1 <= std::max(0.0, r1 - r0) + 0.01 * (1 - high) && r1 >= 0.8 * r0 && r2 >= 0.8 * r1)) {
        // Not steady (waves, modes crossing): the changes' magnitudes bound what is to come if
        // they keep shrinking by at most the largest |ratio| of the three; trusted only with
        // unsteadyMargin to spare.
        const double largest = std::max({std::abs(r0), std::abs(r1), std::abs(r2)});
        if (largest < maxRate) {
            // The largest of the last three changes: one alone may be small where modes cancel.
            const double change = std::max({std::abs(d1), std::abs(d2), std::abs(d3)});
            const double bound = change * largest / (1 - largest) / std::abs(k);
            c.converged = bound * unsteadyMargin < tolerance_;
            if (c.converged) c.estimatedError = bound;
        }
        return c;
    }
    // A ratio still growing (a slower mode taking over) is taken one step further.
    const double rate = r2 + std::max(0.0, r2 - r1);
    if (!(rate < 1)) return c;
    c.rate = rate;
    c.estimatedError = std::abs(d3) * rate / (1 - rate) / std::abs(k);
    c.converged = c.estimatedError < tolerance_;
    return c;
}

} // namespace packfoam::lbm
