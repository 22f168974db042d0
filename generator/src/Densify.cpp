// Soft-sphere densification of Densify.hpp: harmonic overlap energy E = 1/2 sum delta^2,
// minimised by FIRE (Bitzek, Koskinen, Gaehler, Moseler & Gumbsch 2006, PRL 97, 170201)
// while the radii grow slowly, as in force-biased packing (Jodrey & Tory 1985).
#include "packfoam/generator/Densify.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/generator/CellList.hpp"
#include "packfoam/generator/OverlapCheck.hpp"

#include <algorithm>
#include <cstdlib>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <sstream>

namespace packfoam {

namespace {

// Lengths inside are in units of the mean drawn radius, so forces and steps are O(1).
static double envOr(const char* k, double d) { const char* v = std::getenv(k); return v ? std::atof(v) : d; }
static const double growOverlap = envOr("GO", 2e-3);
static const double growStep = envOr("GS", 1e-3);
static const double startFraction = envOr("SF", 0.25);
constexpr double checkInflation = 1e-6; // success: no overlap at radii times (1 + this)
constexpr double pushInflation = 1e-4;  // the final relaxation runs at radii times (1 + this)
static const double skin = envOr("SKIN", 0.3);            // Verlet skin, in mean radii
// FIRE parameters (Bitzek et al. 2006, Table: N_min 5, f_inc 1.1, f_dec 0.5, alpha 0.1, f_alpha 0.99).
static const double fireDt0 = 0.05, fireDtMax = envOr("DTMAX", 0.3);
constexpr double fireInc = 1.1, fireDec = 0.5;
constexpr double fireAlpha0 = 0.1, fireAlphaDec = 0.99;
constexpr int fireNMin = 5;

std::vector<double> drawRadii(const RadiusSampler& sampleRadius, double targetVolume, Rng& rng)
{
    std::vector<double> r;
    double volume = 0;
    while (volume < targetVolume) {
        const double ri = sampleRadius(rng);
        if (!(ri > 0) || !std::isfinite(ri)) {
            std::ostringstream msg;
            msg << "densify: the radius law gave " << ri
                << " m; radii must be finite and > 0 (check radius min/max)";
            throw InputError(msg.str());
        }
        const double v = sphereVolume(ri);
        // Keep the last sphere only if that leaves the volume nearer the target.
        if (volume + v - targetVolume > targetVolume - volume && !r.empty())
            break;
        r.push_back(ri);
        volume += v;
        if (r.size() > 50'000'000)
            throw InputError("densify: more than 5e7 spheres would be needed; use a smaller domain"
                             " or larger radii");
    }
    return r;
}

/// The relaxing system: centres, base radii, the common scale and FIRE's state.
class Relaxer {
public:
    Relaxer(const Box& box, std::vector<double> radii, Rng& rng) : r_(std::move(radii))
    {
        double sum = 0;
        for (double ri : r_)
            sum += ri;
        unit_ = sum / static_cast<double>(r_.size());
        for (double& ri : r_) {
            ri /= unit_;
            rMax_ = std::max(rMax_, ri);
        }
        box_ = box;
        for (int k = 0; k < 3; ++k)
            box_.length[k] = box.length[k] / unit_;
        const std::size_t n = r_.size();
        for (int k = 0; k < 3; ++k) {
            x_[k].resize(n);
            v_[k].assign(n, 0);
            f_[k].assign(n, 0);
            ref_[k].resize(n);
        }
        std::vector<Vec3> p(n);
        for (std::size_t i = 0; i < n; ++i)
            for (int k = 0; k < 3; ++k)
                p[i][k] = uniform(rng, 0, box_.length[k]);
        // Number the spheres along a coarse grid so that neighbours are near in memory.
        const double cell = 4 * rMax_;
        std::vector<std::pair<std::uint64_t, std::size_t>> order(n);
        for (std::size_t i = 0; i < n; ++i) {
            std::uint64_t key = 0;
            for (int k = 2; k >= 0; --k)
                key = key * 1048576u + static_cast<std::uint64_t>(p[i][k] / cell);
            order[i] = {key, i};
        }
        std::sort(order.begin(), order.end());
        std::vector<double> sorted(n);
        for (std::size_t q = 0; q < n; ++q) {
            sorted[q] = r_[order[q].second];
            for (int k = 0; k < 3; ++k)
                x_[k][q] = p[order[q].second][k];
        }
        r_ = std::move(sorted);
        double vol = 0;
        for (double ri : r_)
            vol += sphereVolume(ri);
        baseFraction_ = vol / box_.volume();
    }

    double fraction(double scale) const { return baseFraction_ * scale * scale * scale; }
    double baseFraction() const { return baseFraction_; }

    struct Sweep {
        double maxOverlap = 0;  ///< largest overlap relative to the contact distance, at scale
        bool freeAtCheck = true; ///< no overlap at scale `check`
        double sumOverlap = 0;
        long contacts = 0;
        double minRatio2 = std::numeric_limits<double>::infinity(); ///< min (d/(ri+rj))^2 over listed pairs and walls
    };

    /// One FIRE step at radii scale·r_i; reports overlaps before the step.
    Sweep step(double scale, double check)
    {
        ensureList(scale);
        Sweep sw = forces(scale, check);
        fire();
        return sw;
    }

    /// The largest scale at which the current centres are free of overlaps.
    double freeScale()
    {
        double best = std::numeric_limits<double>::infinity();
        CellList cells(box_, 2 * rMax_ * 4 + skin);
        std::vector<Vec3> p(r_.size());
        for (std::size_t i = 0; i < r_.size(); ++i)
            p[i] = {x_[0][i], x_[1][i], x_[2][i]};
        cells.build(p);
        // Pairs closer than the cell size bound the scale; the walls too.
        cells.forEachPair([&](std::size_t i, std::size_t j) {
            const Vec3 d = cells.separation(p[i], p[j]);
            best = std::min(best, norm(d) / (r_[i] + r_[j]));
        });
        for (std::size_t i = 0; i < r_.size(); ++i)
            for (int k = 0; k < 3; ++k)
                if (!box_.periodic[k])
                    best = std::min(best, std::min(p[i][k], box_.length[k] - p[i][k]) / r_[i]);
        return best;
    }

    long rebuilds() const { return rebuilds_; }
    std::size_t pairCount() const { return pairs_.size(); }
    std::vector<Sphere> spheres() const
    {
        std::vector<Sphere> out(r_.size());
        for (std::size_t i = 0; i < r_.size(); ++i) {
            Vec3 c;
            for (int k = 0; k < 3; ++k) {
                double x = x_[k][i];
                if (box_.periodic[k]) {
                    const double length = box_.length[k];
                    x -= length * std::floor(x / length);
                    if (x >= length)
                        x -= length;
                    if (x < 0)
                        x = 0;
                }
                c[k] = x * unit_;
            }
            // Back to metres: a periodic centre must stay below L after rescaling.
            for (int k = 0; k < 3; ++k)
                if (box_.periodic[k] && !(c[k] < box_.length[k] * unit_))
                    c[k] = std::nextafter(box_.length[k] * unit_, 0.0);
            out[i] = {c, r_[i] * unit_};
        }
        return out;
    }

private:
    void wrapAll()
    {
        for (int k = 0; k < 3; ++k)
            if (box_.periodic[k]) {
                const double length = box_.length[k];
                for (double& x : x_[k])
                    x -= length * std::floor(x / length);
            }
    }

    void ensureList(double scale)
    {
        const std::size_t n = r_.size();
        if (listScale_ > 0) {
            double maxD2 = 0;
            for (std::size_t i = 0; i < n; ++i) {
                const double dx = x_[0][i] - ref_[0][i], dy = x_[1][i] - ref_[1][i],
                             dz = x_[2][i] - ref_[2][i];
                maxD2 = std::max(maxD2, dx * dx + dy * dy + dz * dz);
            }
            if (2 * std::sqrt(maxD2) + std::max(0.0, scale - listScale_) * 2 * rMax_ < skin)
                return;
        }
        wrapAll();
        listScale_ = std::max(scale, 1e-12);
        CellList cells(box_, 2 * listScale_ * rMax_ + skin);
        std::vector<Vec3> p(n);
        for (std::size_t i = 0; i < n; ++i) {
            p[i] = {x_[0][i], x_[1][i], x_[2][i]};
            for (int k = 0; k < 3; ++k)
                ref_[k][i] = x_[k][i];
        }
        cells.build(p);
        pairs_.clear();
        cells.forEachPair([&](std::size_t i, std::size_t j) {
            const Vec3 d = cells.separation(p[i], p[j]);
            const double cut = listScale_ * (r_[i] + r_[j]) + skin;
            if (dot(d, d) < cut * cut)
                pairs_.push_back({static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
        });
        ++rebuilds_;
    }

    double minimumImage(double d, int k) const
    {
        if (!box_.periodic[k])
            return d;
        const double length = box_.length[k];
        if (d > 0.5 * length)
            return d - length;
        if (d < -0.5 * length)
            return d + length;
        return d;
    }

    Sweep forces(double scale, double check)
    {
        const std::size_t n = r_.size();
        for (int k = 0; k < 3; ++k)
            std::fill(f_[k].begin(), f_[k].end(), 0.0);
        Sweep sw;
        double* fx = f_[0].data();
        double* fy = f_[1].data();
        double* fz = f_[2].data();
        const double* px = x_[0].data();
        const double* py = x_[1].data();
        const double* pz = x_[2].data();
        for (const auto& [i, j] : pairs_) {
            const double dx = minimumImage(px[j] - px[i], 0);
            const double dy = minimumImage(py[j] - py[i], 1);
            const double dz = minimumImage(pz[j] - pz[i], 2);
            const double d2 = dx * dx + dy * dy + dz * dz;
            const double sum = r_[i] + r_[j];
            sw.minRatio2 = std::min(sw.minRatio2, d2 / (sum * sum));
            const double contactCheck = check * sum;
            if (d2 >= contactCheck * contactCheck && d2 >= scale * scale * sum * sum)
                continue;
            if (d2 < contactCheck * contactCheck)
                sw.freeAtCheck = false;
            const double contact = scale * sum;
            if (d2 >= contact * contact)
                continue;
            const double d = std::sqrt(d2);
            const double overlap = contact - d;       // delta_ij
            sw.maxOverlap = std::max(sw.maxOverlap, overlap / contact);
            sw.sumOverlap += overlap / contact;
            ++sw.contacts;
            const double g = d > 0 ? overlap / d : 0; // F_i = -delta (x_j - x_i) / d
            fx[i] -= g * dx;
            fy[i] -= g * dy;
            fz[i] -= g * dz;
            fx[j] += g * dx;
            fy[j] += g * dy;
            fz[j] += g * dz;
        }
        for (int k = 0; k < 3; ++k) {
            if (box_.periodic[k])
                continue;
            const double length = box_.length[k];
            const double* p = x_[k].data();
            double* f = f_[k].data();
            for (std::size_t i = 0; i < n; ++i) {
                const double wallRatio = std::min(p[i], length - p[i]) / r_[i];
                sw.minRatio2 = std::min(sw.minRatio2, wallRatio > 0 ? wallRatio * wallRatio : 0.0);
                const double reach = std::max(scale, check) * r_[i];
                if (p[i] >= reach && p[i] <= length - reach)
                    continue;
                if (p[i] < check * r_[i] || p[i] > length - check * r_[i])
                    sw.freeAtCheck = false;
                const double ri = scale * r_[i];
                const double low = ri - p[i], high = p[i] + ri - length;
                if (low > 0) {
                    f[i] += low;
                    sw.maxOverlap = std::max(sw.maxOverlap, low / ri);
                }
                if (high > 0) {
                    f[i] -= high;
                    sw.maxOverlap = std::max(sw.maxOverlap, high / ri);
                }
            }
        }
        return sw;
    }

    /// FIRE: mix the velocity towards the force, adapt the step, and move (Bitzek et al. 2006).
    void fire()
    {
        const std::size_t n = r_.size();
        static const double gd = envOr("GD", 0);
        if (gd > 0) {
            for (int k = 0; k < 3; ++k)
                for (std::size_t i = 0; i < n; ++i)
                    x_[k][i] += gd * f_[k][i];
            return;
        }
        double power = 0, vv = 0, ff = 0;
        for (int k = 0; k < 3; ++k)
            for (std::size_t i = 0; i < n; ++i) {
                v_[k][i] += dt_ * f_[k][i]; // semi-implicit Euler, unit masses
                power += f_[k][i] * v_[k][i];
                vv += v_[k][i] * v_[k][i];
                ff += f_[k][i] * f_[k][i];
            }
        if (power > 0) {
            const double mix = ff > 0 ? alpha_ * std::sqrt(vv / ff) : 0;
            for (int k = 0; k < 3; ++k)
                for (std::size_t i = 0; i < n; ++i)
                    v_[k][i] = (1 - alpha_) * v_[k][i] + mix * f_[k][i];
            if (++positive_ > fireNMin) {
                dt_ = std::min(dt_ * fireInc, fireDtMax);
                alpha_ *= fireAlphaDec;
            }
        } else {
            positive_ = 0;
            dt_ *= fireDec;
            alpha_ = fireAlpha0;
            for (int k = 0; k < 3; ++k)
                std::fill(v_[k].begin(), v_[k].end(), 0.0);
        }
        for (int k = 0; k < 3; ++k)
            for (std::size_t i = 0; i < n; ++i)
                x_[k][i] += dt_ * v_[k][i];
    }

    Box box_;
    std::vector<double> r_;
    double unit_ = 1, rMax_ = 0, baseFraction_ = 0;
    std::array<std::vector<double>, 3> x_, v_, f_, ref_;
    std::vector<std::array<std::uint32_t, 2>> pairs_;
    double listScale_ = 0;
    long rebuilds_ = 0;
    double dt_ = fireDt0, alpha_ = fireAlpha0;
    int positive_ = 0;
};

struct GrowthOutcome {
    bool reached = false; ///< overlap-free at the target scale
    double scale = 0;     ///< scale when stopped
    long sweeps = 0;
};

/// Grows the common scale from `start` towards `target` (infinite: until jammed) while
/// relaxing. Success when the scale is `target`·(1 + pushInflation) and no overlap is left at
/// `target`·(1 + checkInflation). Jammed when the scale grows by less than the tolerance
/// over jammingWindow sweeps.
GrowthOutcome grow(Relaxer& system, double start, double target, const DensifyCoeffs& coeffs,
                   long sweepsLeft)
{
    GrowthOutcome out;
    const double finalScale = std::isfinite(target) ? target * (1 + pushInflation) : target;
    const double check = std::isfinite(target) ? target * (1 + checkInflation) : 0;
    double scale = std::min(start, finalScale);
    double windowStart = scale;
    long sinceWindow = 0;
    while (out.sweeps < sweepsLeft) {
        const Relaxer::Sweep sw = system.step(scale, check);
        ++out.sweeps;
        if (std::isfinite(target) && scale >= finalScale && sw.freeAtCheck) {
            out.reached = true;
            break;
        }
        static const bool useMean = std::getenv("MEAN") != nullptr;
        const double measure = useMean ? (sw.contacts ? sw.sumOverlap / sw.contacts : 0) : sw.maxOverlap;
        if (measure < growOverlap && scale < finalScale)
            scale = std::min(finalScale, scale * (1 + growStep));
        if (std::getenv("DBG") && out.sweeps % 200 == 0) std::fprintf(stderr, "sweep %ld phi %.4f maxov %.2e meanov %.2e contacts %ld\n", out.sweeps, system.fraction(scale), sw.maxOverlap, sw.contacts ? sw.sumOverlap/sw.contacts : 0.0, sw.contacts);
        if (++sinceWindow >= coeffs.jammingWindow) {
            if (scale / windowStart - 1 < coeffs.jammingTolerance)
                break; // jammed, or stuck at the final scale with overlaps left
            windowStart = scale;
            sinceWindow = 0;
        }
    }
    out.scale = scale;
    return out;
}

GrowthOutcome decompress(Relaxer& system, double start, double target, const DensifyCoeffs& coeffs,
                         long sweepsLeft)
{
    GrowthOutcome out;
    static const double kappa = envOr("KAPPA", 1e-3);
    const bool toTarget = std::isfinite(target);
    const double floorScale = toTarget ? target * (1 + pushInflation) : 0;
    const double check = toTarget ? target * (1 + checkInflation) : 0;
    double scale = std::max(start, floorScale);
    double best = 0;
    long sinceBest = 0;
    while (out.sweeps < sweepsLeft) {
        const Relaxer::Sweep sw = system.step(scale, check);
        ++out.sweeps;
        const double inner = std::sqrt(sw.minRatio2);
        if (std::getenv("DBG") && out.sweeps % 500 == 0) std::fprintf(stderr, "sweep %ld out %.4f in %.4f\n", out.sweeps, system.fraction(scale), system.fraction(std::min(inner, scale)));
        if (toTarget && sw.freeAtCheck) {
            out.reached = true;
            break;
        }
        if (!toTarget && inner >= scale) {
            out.reached = true;
            break;
        }
        if (inner > best * (1 + coeffs.jammingTolerance)) {
            best = inner;
            sinceBest = 0;
        } else if (++sinceBest > coeffs.jammingWindow && scale <= floorScale)
            break;
        scale = std::max(floorScale, scale - kappa * (scale - std::min(inner, scale)));
    }
    out.scale = scale;
    if (std::getenv("DBG")) std::fprintf(stderr, "rebuilds %ld pairs %zu\n", system.rebuilds(), system.pairCount());
    return out;
}

void requireBox(const Box& box, const DensifyCoeffs& coeffs)
{
    for (int k = 0; k < 3; ++k)
        if (!(box.length[k] > 0) || !std::isfinite(box.length[k])) {
            std::ostringstream msg;
            msg << "densify: domain edge " << k << " is " << box.length[k] << " m; it must be > 0";
            throw InputError(msg.str());
        }
    if (coeffs.maxSweeps < 1 || coeffs.jammingWindow < 10 || !(coeffs.jammingTolerance > 0)) {
        std::ostringstream msg;
        msg << "densifyCoeffs: maxSweeps " << coeffs.maxSweeps << ", jammingWindow "
            << coeffs.jammingWindow << ", jammingTolerance " << coeffs.jammingTolerance
            << " are not allowed; they must be >= 1, >= 10 and > 0 (e.g. 200000, 2000, 1e-4)";
        throw InputError(msg.str());
    }
}

DensifyResult finish(Relaxer& system, const Box& box, long sweeps)
{
    DensifyResult result;
    result.spheres = system.spheres();
    result.sweeps = sweeps;
    Packing packing{box, result.spheres, {}};
    verifyPacking(packing);
    result.volumeFraction = packing.volumeFraction();
    return result;
}

} // namespace

DensifyResult densifyToFraction(const Box& box, const RadiusSampler& sampleRadius,
                                double targetFraction, const DensifyCoeffs& coeffs, Rng& rng)
{
    requireBox(box, coeffs);
    if (!(targetFraction > 0 && targetFraction < 0.9)) {
        std::ostringstream msg;
        msg << "densify: volumeFraction " << targetFraction
            << " is not allowed; it must be in (0, 0.9) (random close packing of equal spheres "
               "is about 0.64)";
        throw InputError(msg.str());
    }
    Relaxer system(box, drawRadii(sampleRadius, targetFraction * box.volume(), rng), rng);
    const double start = std::cbrt(startFraction / system.baseFraction());
    const GrowthOutcome out = std::getenv("DEC") ? decompress(system, start, 1.0, coeffs, coeffs.maxSweeps) : grow(system, std::min(1.0, start), 1.0, coeffs, coeffs.maxSweeps);
    if (!out.reached) {
        const double reached = system.fraction(std::min(1.0, system.freeScale()));
        std::ostringstream msg;
        msg.precision(4);
        msg << "densify: could not reach volumeFraction " << system.baseFraction()
            << " without overlaps: the packing "
            << (out.sweeps >= coeffs.maxSweeps ? "ran out of densifyCoeffs.maxSweeps"
                                               : "jammed")
            << " at a volume fraction of " << reached << " (overlap-free) after " << out.sweeps
            << " sweeps; lower volumeFraction"
            << (out.sweeps >= coeffs.maxSweeps ? " or raise maxSweeps" : "")
            << " (leave it out to get the jamming fraction)";
        throw NumericalError(msg.str());
    }
    return finish(system, box, out.sweeps);
}

DensifyResult densifyToJamming(const Box& box, const RadiusSampler& sampleRadius,
                               const DensifyCoeffs& coeffs, Rng& rng)
{
    requireBox(box, coeffs);
    constexpr double guess = 0.64;
    Relaxer probe(box, drawRadii(sampleRadius, guess * box.volume(), rng), rng);
    const double start = std::cbrt(startFraction / probe.baseFraction());
    const GrowthOutcome jam = grow(probe, start, std::numeric_limits<double>::infinity(), coeffs,
                                   coeffs.maxSweeps);
    long sweeps = jam.sweeps;
    double target = probe.fraction(probe.freeScale());
    for (int attempt = 0;; ++attempt) {
        try {
            DensifyCoeffs rest = coeffs;
            rest.maxSweeps = std::max(1L, coeffs.maxSweeps - sweeps);
            DensifyResult result = densifyToFraction(box, sampleRadius, target, rest, rng);
            result.sweeps += sweeps;
            result.jammed = true;
            return result;
        } catch (const NumericalError&) {
            if (attempt >= 3)
                throw;
            target *= 0.995;
        }
    }
}

} // namespace packfoam
