// Where sphere centres should lie: an independent 1-D density per axis (uniform, normal,
// exponential, table) on [0, L], as in the paper's Tables 4 and 5. Their product f(x,y,z)
// integrates to 1 over the box and drives the filter s = alpha v^2 f / v_g (Algorithm 3).
#pragma once

#include "packfoam/core/Dictionary.hpp"
#include "packfoam/core/Json.hpp"
#include "packfoam/core/Packing.hpp"

#include <array>
#include <memory>
#include <string>

namespace packfoam {

/// A density on [0, length] of one axis, normalised to integrate to 1 there.
class AxisDensity {
public:
    /// Reads `{ distribution uniform|normal|exponential|table; ... }`:
    ///   normal: mean stdDev (lengths, times scale), truncated to [0, L]
    ///   exponential: rate (per length unit, divided by scale), f ∝ exp(-rate x) from x = 0
    ///   table: ((x pdf) ...) piecewise linear over [0, L] (x times scale)
    static AxisDensity fromDict(const Dictionary& dict, double length, double scale);
    static AxisDensity uniform(double length);

    AxisDensity(const AxisDensity&);
    AxisDensity& operator=(const AxisDensity&);
    AxisDensity(AxisDensity&&) noexcept;
    AxisDensity& operator=(AxisDensity&&) noexcept;
    ~AxisDensity();

    double pdf(double x) const;      ///< [1/m]; 0 outside [0, L]
    double cdf(double x) const;      ///< P(X <= x) on [0, L]
    double maxPdf() const;           ///< sup of pdf on [0, L]
    bool isUniform() const;
    double length() const;
    std::string name() const;
    Json toJson() const;             ///< the density as given, SI units

private:
    struct Impl;
    explicit AxisDensity(std::unique_ptr<Impl> impl);
    std::unique_ptr<Impl> impl_;
};

class PositionDensity {
public:
    /// Reads the optional `position { x {...} y {...} z {...} }` sub-dictionary; axes left
    /// out (or a null dict) are uniform.
    static PositionDensity fromDict(const Dictionary* dict, const Box& box, double scale);
    static PositionDensity uniform(const Box& box);

    const AxisDensity& axis(int i) const { return axes_[i]; }
    /// f(x,y,z) = fx(x) fy(y) fz(z) [1/m^3]; integrates to 1 over the box.
    double pdf(const Vec3& p) const;
    double maxPdf() const;
    bool isUniform() const;
    Json toJson() const;

private:
    explicit PositionDensity(std::array<AxisDensity, 3> axes) : axes_(std::move(axes)) {}
    std::array<AxisDensity, 3> axes_;
};

} // namespace packfoam
