// The radius law of a packing. Analytic laws by number use Boost.Math CDFs and quantiles,
// truncated to [a, b] by F^-1(F(a) + u (F(b) - F(a))); volume-basis laws (number density
// f(r)/r^3) and tabulated laws are inverted from one fine cumulative table.
#include "packfoam/generator/SizeDistribution.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <boost/math/distributions/exponential.hpp>
#include <boost/math/distributions/lognormal.hpp>
#include <boost/math/distributions/normal.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <type_traits>
#include <variant>
#include <vector>

namespace packfoam {

namespace {

// Double-precision evaluation (no promotion to long double): sample() is on a hot path.
using Policy = boost::math::policies::policy<boost::math::policies::promote_double<false>>;
using NormalLaw = boost::math::normal_distribution<double, Policy>;
using LognormalLaw = boost::math::lognormal_distribution<double, Policy>;
using ExponentialLaw = boost::math::exponential_distribution<double, Policy>;

/// Probability left beyond an unbounded tail (the finite support of the header).
constexpr double tailCut = 1e-12;
/// A truncation window holding less than this probability is an input error.
constexpr double minWindowMass = 1e-9;

/// A density tabulated at nodes and taken as piecewise linear between them: its CDF is
/// piecewise quadratic and inverted exactly, so cdf() and quantile() are mutual inverses.
/// Also keeps the cumulative first and third moments for mean radius and volumeCdf.
class CumulativeTable {
public:
    CumulativeTable() = default;

    /// Tabulates `pdf` (unnormalised, >= 0) on [lo, hi] from the seed nodes `seeds`
    /// (sorted, inside [lo, hi]), bisecting intervals where the trapezoid rule errs.
    CumulativeTable(const std::function<double(double)>& pdf, std::vector<double> seeds,
                    bool refine)
    {
        r_ = std::move(seeds);
        p_.resize(r_.size());
        for (std::size_t i = 0; i < r_.size(); ++i) p_[i] = pdf(r_[i]);
        if (refine) refineNodes(pdf);
        finish();
    }

    double lo() const { return r_.front(); }
    double hi() const { return r_.back(); }
    double total() const { return c_.back(); }

    double cdf(double r) const
    {
        if (r <= r_.front()) return 0;
        if (r >= r_.back()) return 1;
        const std::size_t i = interval(r);
        const double x = r - r_[i];
        const double s = slope(i);
        return std::min(1.0, (c_[i] + x * (p_[i] + 0.5 * s * x)) / c_.back());
    }

    double quantile(double u) const
    {
        if (!(u > 0)) return r_.front();
        if (u >= 1) return r_.back();
        const double t = u * c_.back();
        std::size_t i = guide_[std::min(guide_.size() - 1,
                                        static_cast<std::size_t>(u * static_cast<double>(guide_.size())))];
        while (i + 2 < c_.size() && c_[i + 1] < t) ++i;
        return invertInterval(i, t - c_[i]);
    }

    /// Fraction of the r^3-weighted mass below r.
    double volumeCdf(double r) const
    {
        if (r <= r_.front()) return 0;
        if (r >= r_.back()) return 1;
        const std::size_t i = interval(r);
        return std::min(1.0, (m3_[i] + moment3(i, r_[i], r)) / m3_.back());
    }

    /// Mean of r and of r^3 under the normalised density.
    double mean1() const { return m1_.back() / c_.back(); }
    double mean3() const { return m3_.back() / c_.back(); }

private:
    double slope(std::size_t i) const { return (p_[i + 1] - p_[i]) / (r_[i + 1] - r_[i]); }

    std::size_t interval(double r) const
    {
        auto it = std::upper_bound(r_.begin(), r_.end(), r);
        return std::min<std::size_t>(static_cast<std::size_t>(it - r_.begin()) - 1, r_.size() - 2);
    }

    /// x in [r_i, r_i+1] with ∫_{r_i}^{x} pdf = d: root of p_i y + s y^2 / 2 = d.
    double invertInterval(std::size_t i, double d) const
    {
        const double h = r_[i + 1] - r_[i];
        const double s = slope(i);
        const double disc = p_[i] * p_[i] + 2 * s * d;
        const double denom = p_[i] + std::sqrt(std::max(0.0, disc));
        double y = denom > 0 ? 2 * d / denom : 0; // stable form of (-p + sqrt(p^2 + 2 s d)) / s
        y = std::clamp(y, 0.0, h);
        return r_[i] + y;
    }

    /// ∫_a^b r^3 pdf(r) dr over part of interval i: 3-point Gauss-Legendre, exact for the
    /// quartic integrand (degree 5).
    double moment3(std::size_t i, double a, double b) const
    {
        static constexpr double node = 0.7745966692414834; // sqrt(3/5)
        const double m = 0.5 * (a + b), hw = 0.5 * (b - a), s = slope(i);
        auto f = [&](double r) { return r * r * r * (p_[i] + s * (r - r_[i])); };
        return hw * (5.0 / 9.0 * (f(m - hw * node) + f(m + hw * node)) + 8.0 / 9.0 * f(m));
    }

    void refineNodes(const std::function<double(double)>& pdf)
    {
        // Bisect while the trapezoid mass of an interval differs from the two-half estimate
        // by more than a tiny fraction of the whole (the steep parts of f/r^3).
        constexpr std::size_t maxNodes = 1u << 18;
        for (int pass = 0; pass < 12 && r_.size() < maxNodes; ++pass) {
            double total = 0;
            for (std::size_t i = 0; i + 1 < r_.size(); ++i)
                total += 0.5 * (r_[i + 1] - r_[i]) * (p_[i] + p_[i + 1]);
            const double tol = 1e-10 * total;
            std::vector<double> r{r_.front()}, p{p_.front()};
            bool changed = false;
            for (std::size_t i = 0; i + 1 < r_.size(); ++i) {
                const double h = r_[i + 1] - r_[i];
                const double mid = r_[i] + 0.5 * h;
                if (mid > r_[i] && mid < r_[i + 1] && r.size() < maxNodes) {
                    const double pm = pdf(mid);
                    const double coarse = 0.5 * h * (p_[i] + p_[i + 1]);
                    const double fine = 0.25 * h * (p_[i] + 2 * pm + p_[i + 1]);
                    if (std::abs(coarse - fine) > tol) {
                        r.push_back(mid);
                        p.push_back(pm);
                        changed = true;
                    }
                }
                r.push_back(r_[i + 1]);
                p.push_back(p_[i + 1]);
            }
            r_.swap(r);
            p_.swap(p);
            if (!changed) break;
        }
    }

    void finish()
    {
        const std::size_t n = r_.size();
        c_.assign(n, 0);
        m1_.assign(n, 0);
        m3_.assign(n, 0);
        for (std::size_t i = 0; i + 1 < n; ++i) {
            const double h = r_[i + 1] - r_[i];
            c_[i + 1] = c_[i] + 0.5 * h * (p_[i] + p_[i + 1]);
            // ∫ r pdf over a linear pdf: Simpson is exact for the quadratic integrand.
            const double mid = r_[i] + 0.5 * h;
            m1_[i + 1] = m1_[i] + h / 6 * (r_[i] * p_[i] + 4 * mid * 0.5 * (p_[i] + p_[i + 1])
                                           + r_[i + 1] * p_[i + 1]);
            m3_[i + 1] = m3_[i] + moment3(i, r_[i], r_[i + 1]);
        }
        // Guide table: guide_[k] is the interval holding the quantile k / size (Chen & Asau
        // 1974), so that sampling costs O(1) on average.
        guide_.resize(n);
        std::size_t i = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const double t = static_cast<double>(k) / static_cast<double>(n) * c_.back();
            while (i + 2 < n && c_[i + 1] < t) ++i;
            guide_[k] = i;
        }
    }

    std::vector<double> r_, p_, c_, m1_, m3_;
    std::vector<std::size_t> guide_;
};

enum class Kind { Constant, Uniform, Normal, Lognormal, Exponential, Table };

const char* kindName(Kind k)
{
    switch (k) {
    case Kind::Constant: return "constant";
    case Kind::Uniform: return "uniform";
    case Kind::Normal: return "normal";
    case Kind::Lognormal: return "lognormal";
    case Kind::Exponential: return "exponential";
    case Kind::Table: return "table";
    }
    return "?";
}

/// Evenly spaced nodes on [lo, hi], n >= 2.
void appendLinear(std::vector<double>& v, double lo, double hi, std::size_t n)
{
    for (std::size_t i = 0; i < n; ++i)
        v.push_back(lo + (hi - lo) * static_cast<double>(i) / static_cast<double>(n - 1));
}

void sortUnique(std::vector<double>& v, double lo, double hi)
{
    for (auto& x : v) x = std::clamp(x, lo, hi);
    v.push_back(lo);
    v.push_back(hi);
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
}

} // namespace

struct SizeDistribution::Impl {
    Kind kind = Kind::Constant;
    Basis basis = Basis::Number;
    std::variant<std::monostate, NormalLaw, LognormalLaw, ExponentialLaw> law; ///< analytic laws
    double shift = 0;        ///< exponential: the law is that of r - shift
    double lo = 0, hi = 0;   ///< support [m]
    double fLo = 0, fHi = 1; ///< F(lo), F(hi) of the untruncated law
    double qLo = 1, qHi = 0; ///< complements 1 - F
    double mass = 1;         ///< probability of the window
    bool useComplement = false;
    bool analyticNumber = false; ///< cdf/quantile/sample from Boost, not the table
    CumulativeTable table;   ///< the number density (always built: volumeCdf, moments)
    Json given;              ///< the law as given, SI units

    double lawCdf(double r) const
    {
        return std::visit([&](const auto& d) -> double {
            if constexpr (std::is_same_v<std::decay_t<decltype(d)>, std::monostate>) return 0.0;
            else return boost::math::cdf(d, r - shift);
        }, law);
    }
    double lawCdfComplement(double r) const
    {
        return std::visit([&](const auto& d) -> double {
            if constexpr (std::is_same_v<std::decay_t<decltype(d)>, std::monostate>) return 1.0;
            else return boost::math::cdf(boost::math::complement(d, r - shift));
        }, law);
    }
    double lawQuantile(double p) const
    {
        return std::visit([&](const auto& d) -> double {
            if constexpr (std::is_same_v<std::decay_t<decltype(d)>, std::monostate>) return 0.0;
            else return boost::math::quantile(d, p) + shift;
        }, law);
    }
    double lawQuantileComplement(double q) const
    {
        return std::visit([&](const auto& d) -> double {
            if constexpr (std::is_same_v<std::decay_t<decltype(d)>, std::monostate>) return 0.0;
            else return boost::math::quantile(boost::math::complement(d, q)) + shift;
        }, law);
    }
    double lawPdf(double r) const
    {
        if (kind == Kind::Uniform) return (r >= lo && r <= hi) ? 1.0 : 0.0;
        return std::visit([&](const auto& d) -> double {
            if constexpr (std::is_same_v<std::decay_t<decltype(d)>, std::monostate>) return 0.0;
            else {
                const double x = r - shift;
                if (!(x >= boost::math::support(d).first)) return 0.0;
                return boost::math::pdf(d, x);
            }
        }, law);
    }

    /// Truncated analytic cdf of the given law on [lo, hi].
    double truncatedCdf(double r) const
    {
        if (r <= lo) return 0;
        if (r >= hi) return 1;
        if (kind == Kind::Uniform) return (r - lo) / (hi - lo);
        const double v = useComplement ? (qLo - lawCdfComplement(r)) / mass
                                       : (lawCdf(r) - fLo) / mass;
        return std::clamp(v, 0.0, 1.0);
    }

    double truncatedQuantile(double u) const
    {
        if (kind == Kind::Uniform) return lo + (hi - lo) * u;
        double r;
        if (useComplement) r = lawQuantileComplement(std::max(qLo - u * mass, qHi));
        else r = lawQuantile(std::min(fLo + u * mass, fHi));
        return std::clamp(r, lo, hi);
    }
};

SizeDistribution::SizeDistribution(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
SizeDistribution::SizeDistribution(const SizeDistribution& o)
    : impl_(std::make_unique<Impl>(*o.impl_)) {}
SizeDistribution& SizeDistribution::operator=(const SizeDistribution& o)
{
    if (this != &o) impl_ = std::make_unique<Impl>(*o.impl_);
    return *this;
}
SizeDistribution::SizeDistribution(SizeDistribution&&) noexcept = default;
SizeDistribution& SizeDistribution::operator=(SizeDistribution&&) noexcept = default;
SizeDistribution::~SizeDistribution() = default;

SizeDistribution SizeDistribution::constant(double r)
{
    if (!(r > 0) || !std::isfinite(r))
        throw InputError("constant radius " + formatNumber(r) + " is not allowed; a radius must be > 0");
    auto impl = std::make_unique<Impl>();
    impl->kind = Kind::Constant;
    impl->lo = impl->hi = r;
    impl->given = Json{{"distribution", "constant"}, {"radius", r}};
    return SizeDistribution(std::move(impl));
}

SizeDistribution SizeDistribution::fromDict(const Dictionary& dict, double scale)
{
    if (!(scale > 0) || !std::isfinite(scale))
        throw InputError(dict.source() + ": scale " + formatNumber(scale) + " must be > 0");
    const std::string dist = dict.getChoice(
        "distribution", {"constant", "uniform", "normal", "lognormal", "exponential", "table"});
    if (dist == "constant") { // equal spheres: `distribution constant; radius r;`
        const double r = dict.getScalar("radius", Range::positive()) * scale;
        dict.warnUnused({"distribution", "radius"});
        return constant(r);
    }
    auto impl = std::make_unique<Impl>();
    Impl& d = *impl;
    const std::string basisWord = dict.getChoice("basis", {"number", "volume"}, "number");
    d.basis = basisWord == "volume" ? Basis::Volume : Basis::Number;
    const bool volume = d.basis == Basis::Volume;
    d.given = Json{{"distribution", dist}, {"basis", basisWord}};

    // Optional truncation window, lengths times scale.
    const auto minGiven = dict.findScalar("min", Range::nonNegative());
    const auto maxGiven = dict.findScalar("max", Range::positive());
    if (minGiven && maxGiven && !(*minGiven < *maxGiven))
        dict.fail("max", formatNumber(*maxGiven) + " must be greater than min "
                             + formatNumber(*minGiven) + "; swap them or widen the window");
    const double wMin = minGiven ? *minGiven * scale : 0.0;
    const double wMax = maxGiven ? *maxGiven * scale : std::numeric_limits<double>::infinity();
    if (minGiven) d.given["min"] = wMin;
    if (maxGiven) d.given["max"] = wMax;

    auto needPositiveMinForVolume = [&](const char* why) {
        if (!volume || wMin > 0) return;
        const std::string reason = std::string("the number density f(r)/r^3 of a volume-basis ")
            + dist + " law " + why + " is not integrable at r = 0; give 'min <radius>;' (> 0)";
        if (minGiven) dict.fail("min", "0 is not allowed with basis volume: " + reason);
        dict.fail("basis", "volume needs a min > 0: " + reason);
    };

    std::vector<double> seeds;     // table nodes (the given law's own structure)
    std::function<double(double)> givenPdf;

    if (dist == "uniform") {
        d.kind = Kind::Uniform;
        const double a = dict.getScalar("min", Range::nonNegative()) * scale;
        const double b = dict.getScalar("max", Range::positive()) * scale;
        needPositiveMinForVolume("= 1/r^3");
        d.lo = a;
        d.hi = b;
        d.fLo = 0;
        d.fHi = 1;
        d.mass = 1;
    } else if (dist == "table") {
        d.kind = Kind::Table;
        const auto rows = dict.getTable("table", 2);
        if (rows.size() < 2)
            dict.fail("table", "has " + std::to_string(rows.size())
                                   + " row(s); give at least two rows ((r0 pdf0) (r1 pdf1) ...)");
        std::vector<double> tr, tp;
        double pmax = 0;
        for (std::size_t i = 0; i < rows.size(); ++i) {
            const double r = rows[i][0], p = rows[i][1];
            if (r < 0)
                dict.fail("table", "row " + std::to_string(i + 1) + ": radius " + formatNumber(r)
                                       + " is negative; radii must be >= 0");
            if (i > 0 && !(r > rows[i - 1][0]))
                dict.fail("table", "row " + std::to_string(i + 1) + ": radius " + formatNumber(r)
                                       + " is not greater than the previous one ("
                                       + formatNumber(rows[i - 1][0])
                                       + "); list radii in strictly increasing order");
            if (p < 0)
                dict.fail("table", "row " + std::to_string(i + 1) + ": pdf " + formatNumber(p)
                                       + " is negative; a density must be >= 0");
            tr.push_back(r * scale);
            tp.push_back(p);
            pmax = std::max(pmax, p);
        }
        if (!(pmax > 0))
            dict.fail("table", "has a pdf that is zero everywhere; give at least one positive value");
        d.lo = std::max(tr.front(), wMin);
        d.hi = std::min(tr.back(), wMax);
        givenPdf = [tr, tp](double r) {
            if (r < tr.front() || r > tr.back()) return 0.0;
            auto it = std::upper_bound(tr.begin(), tr.end(), r);
            std::size_t i = std::min<std::size_t>(static_cast<std::size_t>(it - tr.begin()) - 1,
                                                  tr.size() - 2);
            const double t = (r - tr[i]) / (tr[i + 1] - tr[i]);
            return tp[i] + t * (tp[i + 1] - tp[i]);
        };
        seeds = tr;
        Json rowsJson = Json::array();
        for (std::size_t i = 0; i < tr.size(); ++i) rowsJson.push_back({tr[i], tp[i]});
        d.given["table"] = rowsJson;
        if (!(d.lo < d.hi))
            dict.fail(minGiven ? "min" : "max", "the window [" + formatNumber(d.lo / scale) + ", "
                          + formatNumber(d.hi / scale) + "] leaves nothing of the table; widen it");
        if (volume && !(d.lo > 0))
            dict.fail("table", "basis volume needs radii > 0: the number density f(r)/r^3 is not "
                               "integrable at r = 0; start the table above 0 or give 'min <radius>;'");
    } else {
        if (dist == "normal") {
            d.kind = Kind::Normal;
            const double mean = dict.getScalar("mean", Range::positive()) * scale;
            const double sd = dict.getScalar("stdDev", Range::positive()) * scale;
            d.law = NormalLaw(mean, sd);
            d.given["mean"] = mean;
            d.given["stdDev"] = sd;
            needPositiveMinForVolume("(finite at 0)");
        } else if (dist == "lognormal") {
            d.kind = Kind::Lognormal;
            const bool byMedian = dict.found("median") || dict.found("gsd");
            const bool byMoments = dict.found("mu") || dict.found("sigma");
            if (byMedian && byMoments)
                dict.fail(dict.found("mu") ? "mu" : "sigma",
                          "cannot be combined with median/gsd; give either 'median' and 'gsd' "
                          "or 'mu' and 'sigma'");
            if (!byMedian && !byMoments)
                dict.fail("distribution", "lognormal needs either 'median <r>; gsd <g>;' (gsd > 1) "
                                          "or 'mu <m>; sigma <s>;' (of ln r, sigma > 0)");
            double mu, sigma;
            if (byMedian) {
                const double median = dict.getScalar("median", Range::positive()) * scale;
                const double gsd = dict.getScalar("gsd", Range{1, std::numeric_limits<double>::infinity(), true, false});
                mu = std::log(median);
                sigma = std::log(gsd);
                d.given["median"] = median;
                d.given["gsd"] = gsd;
            } else {
                mu = dict.getScalar("mu") + std::log(scale);
                sigma = dict.getScalar("sigma", Range::positive());
                d.given["mu"] = mu;
                d.given["sigma"] = sigma;
            }
            d.law = LognormalLaw(mu, sigma);
        } else {
            d.kind = Kind::Exponential;
            const double rate = dict.getScalar("rate", Range::positive()) / scale;
            d.law = ExponentialLaw(rate);
            d.shift = wMin;
            d.given["rate"] = rate;
            needPositiveMinForVolume("(finite at min)");
        }
        // Finite support: the window, with each unbounded (or farther) tail cut at 1e-12.
        const double tailLo = d.kind == Kind::Exponential ? wMin : d.lawQuantile(tailCut);
        const double tailHi = d.lawQuantileComplement(tailCut);
        d.lo = std::max(wMin, tailLo);
        d.hi = std::min(wMax, tailHi);
        if (d.kind == Kind::Lognormal && volume) {
            // The number law of a volume lognormal is lognormal(mu - 3 sigma^2, sigma)
            // (Hatch & Choate 1929): cut the lower tail where that law has 1e-12 left.
            const auto& ln = std::get<LognormalLaw>(d.law);
            const LognormalLaw numberLaw(ln.location() - 3 * ln.scale() * ln.scale(), ln.scale());
            d.lo = std::max(wMin, boost::math::quantile(numberLaw, tailCut));
        }
        if (!(d.lo < d.hi)) {
            dict.fail(minGiven ? "min" : "max",
                      "window [" + formatNumber(wMin / scale) + ", " + formatNumber(wMax / scale)
                          + "] holds (numerically) no probability of this " + dist
                          + " law, whose support is [" + formatNumber(tailLo / scale) + ", "
                          + formatNumber(tailHi / scale) + "]; move or widen the window");
        }
        d.fLo = d.lawCdf(d.lo);
        d.fHi = d.lawCdf(d.hi);
        d.qLo = d.lawCdfComplement(d.lo);
        d.qHi = d.lawCdfComplement(d.hi);
        d.useComplement = d.fLo > 0.5;
        d.mass = d.useComplement ? d.qLo - d.qHi : d.fHi - d.fLo;
        if (!(d.mass >= minWindowMass))
            dict.fail(minGiven ? "min" : "max",
                      "window [" + formatNumber(d.lo / scale) + ", " + formatNumber(d.hi / scale)
                          + "] holds a probability of " + formatNumber(d.mass) + " of this "
                          + dist + " law (below " + formatNumber(minWindowMass)
                          + "); move the window toward the bulk of the law or widen it");
    }

    if (!givenPdf) givenPdf = [&d](double r) { return d.lawPdf(r); };

    // Seed nodes: even in r, even in the given law's probability (where it has mass), even
    // in log r (the steep small-radius part of f/r^3), and the table's own knots.
    appendLinear(seeds, d.lo, d.hi, 4096);
    if (d.kind != Kind::Uniform && d.kind != Kind::Table) {
        for (std::size_t i = 1; i < 4096; ++i)
            seeds.push_back(d.truncatedQuantile(static_cast<double>(i) / 4096.0));
    }
    if (volume && d.lo > 0) {
        const double la = std::log(d.lo), lb = std::log(d.hi);
        for (std::size_t i = 0; i < 2048; ++i)
            seeds.push_back(std::exp(la + (lb - la) * static_cast<double>(i) / 2047.0));
    }
    sortUnique(seeds, d.lo, d.hi);
    const bool tableIsExact = d.kind == Kind::Table && !volume;
    if (volume) {
        d.table = CumulativeTable([&](double r) { return givenPdf(r) / (r * r * r); },
                                  std::move(seeds), true);
    } else {
        d.table = CumulativeTable(givenPdf, std::move(seeds), !tableIsExact && d.kind != Kind::Uniform);
    }
    if (!(d.table.total() > 0) || !std::isfinite(d.table.total()))
        dict.fail("distribution", "the " + dist + " law has no probability on ["
                                      + formatNumber(d.lo / scale) + ", " + formatNumber(d.hi / scale)
                                      + "]; check its parameters");
    d.analyticNumber = !volume && d.kind != Kind::Table;
    d.given["support"] = {d.lo, d.hi};

    if (dist == "uniform") dict.warnUnused({"distribution", "basis", "min", "max"});
    else if (dist == "normal") dict.warnUnused({"distribution", "basis", "mean", "stdDev", "min", "max"});
    else if (dist == "lognormal")
        dict.warnUnused({"distribution", "basis", "median", "gsd", "mu", "sigma", "min", "max"});
    else if (dist == "exponential") dict.warnUnused({"distribution", "basis", "rate", "min", "max"});
    else dict.warnUnused({"distribution", "basis", "table", "min", "max"});
    return SizeDistribution(std::move(impl));
}

double SizeDistribution::sample(Rng& rng) const
{
    const Impl& d = *impl_;
    const double u = uniform01(rng);
    switch (d.kind) {
    case Kind::Constant: return d.lo;
    case Kind::Uniform:
        if (d.basis == Basis::Number) return d.lo + (d.hi - d.lo) * u;
        break;
    case Kind::Exponential:
        if (d.basis == Basis::Number) {
            // Closed form of the truncated exponential quantile (faster than the generic path).
            const double rate = std::get<ExponentialLaw>(d.law).lambda();
            return std::min(d.hi, d.lo - std::log1p(-u * d.mass) / rate);
        }
        break;
    default: break;
    }
    return d.analyticNumber ? d.truncatedQuantile(u) : d.table.quantile(u);
}

double SizeDistribution::cdf(double r) const
{
    const Impl& d = *impl_;
    if (d.kind == Kind::Constant) return r >= d.lo ? 1.0 : 0.0;
    return d.analyticNumber ? d.truncatedCdf(r) : d.table.cdf(r);
}

double SizeDistribution::volumeCdf(double r) const
{
    const Impl& d = *impl_;
    if (d.kind == Kind::Constant) return r >= d.lo ? 1.0 : 0.0;
    if (d.basis == Basis::Volume && d.kind != Kind::Table) return d.truncatedCdf(r);
    return d.table.volumeCdf(r);
}

double SizeDistribution::quantile(double p) const
{
    const Impl& d = *impl_;
    if (d.kind == Kind::Constant) return d.lo;
    if (!(p >= 0 && p <= 1))
        throw InputError("SizeDistribution::quantile: probability " + formatNumber(p)
                         + " is outside [0, 1]");
    return d.analyticNumber ? d.truncatedQuantile(p) : d.table.quantile(p);
}

double SizeDistribution::minRadius() const { return impl_->lo; }
double SizeDistribution::maxRadius() const { return impl_->hi; }

double SizeDistribution::meanRadius() const
{
    const Impl& d = *impl_;
    return d.kind == Kind::Constant ? d.lo : d.table.mean1();
}

double SizeDistribution::meanVolume() const
{
    const Impl& d = *impl_;
    const double r3 = d.kind == Kind::Constant ? d.lo * d.lo * d.lo : d.table.mean3();
    return 4.0 / 3.0 * std::numbers::pi * r3;
}

SizeDistribution::Basis SizeDistribution::basis() const { return impl_->basis; }
std::string SizeDistribution::name() const { return kindName(impl_->kind); }
Json SizeDistribution::toJson() const { return impl_->given; }

} // namespace packfoam
