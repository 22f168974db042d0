// Goodness-of-fit statistics that show a packing follows its laws: sample moments as SPSS
// reports them (the paper's Table 4), Pearson's chi-square (Table 3), Kolmogorov-Smirnov
// (Marsaglia, Tsang & Wang 2003; Stephens 1970) and Shapiro-Wilk (Royston 1992, 1995).
#pragma once

#include <cstddef>
#include <functional>
#include <vector>

namespace packfoam {

/// A test statistic, its p-value (probability under H0 of a value at least as extreme)
/// and, where it has one, its degrees of freedom.
struct TestResult {
    double statistic = 0;
    double pValue = 1;
    int dof = 0;
};

/// Sample moments: stdDev with n - 1; skewness G1 and excess kurtosis G2 are the adjusted
/// Fisher-Pearson estimators SPSS and Excel report, with their standard errors
/// (Joanes & Gill 1998). G1 and its error are NaN for n < 3, G2 and its error for n < 4.
struct Moments {
    std::size_t n = 0;
    double mean = 0;
    double stdDev = 0;
    double skewness = 0;
    double excessKurtosis = 0;
    double skewnessStdError = 0;
    double kurtosisStdError = 0;
};

/// Moments of a sample (n >= 2; InputError otherwise).
Moments moments(const std::vector<double>& sample);

/// Pearson's chi-square of observed against expected counts; dof = bins - constraints,
/// p from the chi-square upper tail. Expected counts must be > 0 and dof >= 1.
TestResult chiSquare(const std::vector<double>& observed, const std::vector<double>& expected,
                     int constraints = 1);

/// Chi-square of a sample against a CDF over `bins` equal-width bins on [lo, hi] (the paper's
/// Table 3: 10 bins on (0.05, 0.15)). The test is conditional on [lo, hi]: values outside
/// are not counted, expected counts are n_in (F(b_i) - F(b_i-1)) / (F(hi) - F(lo)).
TestResult chiSquareAgainstCdf(const std::vector<double>& sample,
                               const std::function<double(double)>& cdf, double lo, double hi,
                               int bins);

/// One-sample Kolmogorov-Smirnov D = sup |F_n - F| against a continuous CDF, two-sided p.
TestResult kolmogorovSmirnov(std::vector<double> sample, const std::function<double(double)>& cdf);

/// Kolmogorov-Smirnov with a weighted ECDF (weights r^3 test a volume-basis law); p from
/// the Kish effective size n_eff = (sum w)^2 / sum w^2.
TestResult kolmogorovSmirnovWeighted(const std::vector<double>& sample,
                                     const std::vector<double>& weights,
                                     const std::function<double(double)>& cdf);

/// P(D_n >= d) for the two-sided one-sample statistic: exact (Marsaglia, Tsang & Wang 2003)
/// while n d < 50, else the Kolmogorov limit with Stephens' (1970) finite-n correction.
double kolmogorovSmirnovPValue(std::size_t n, double d);

/// Shapiro-Wilk W for normality and its p-value, Royston's approximation (1992, 1995;
/// Applied Statistics algorithm AS R94), 3 <= n <= 5000.
TestResult shapiroWilk(std::vector<double> sample);

} // namespace packfoam
