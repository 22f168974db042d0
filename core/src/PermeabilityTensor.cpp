// The permeability tensor from its three columns: principal values and axes of the symmetric
// part with Eigen's SelfAdjointEigenSolver (tridiagonalisation and symmetric QR, to rounding),
// the anisotropy and the asymmetry (PermeabilityTensor.hpp); its permeability.json keys and log.
#include "packfoam/core/PermeabilityTensor.hpp"

#include "packfoam/core/EnumNames.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/core/PoreSpaceMeasures.hpp"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>

namespace packfoam {

PermeabilityTensor permeabilityTensor(const Matrix3& k, double floor)
{
    PermeabilityTensor t;
    t.k = k;
    Eigen::Matrix3d symmetric;
    double diagonal = 0, skew = 0;
    for (int i = 0; i < 3; ++i) {
        diagonal = std::max(diagonal, std::abs(k[i][i]));
        t.meanDiagonal += k[i][i] / 3;
        for (int j = 0; j < 3; ++j) {
            symmetric(i, j) = 0.5 * (k[i][j] + k[j][i]);
            skew = std::max(skew, std::abs(k[i][j] - k[j][i]));
        }
    }
    t.asymmetry = diagonal > 0 ? skew / diagonal : 0;
    // Finite input only: Eigen checks nothing in a Release build.
    bool finite = true;
    for (const auto& row : k)
        for (double v : row) finite = finite && std::isfinite(v);
    if (!finite || diagonal == 0) return t;
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(symmetric);
    const Eigen::Vector3d values = solver.eigenvalues();   // ascending
    const Eigen::Matrix3d vectors = solver.eigenvectors(); // columns
    for (int n = 0; n < 3; ++n) {
        const int from = 2 - n; // largest first
        t.principal[n] = values(from);
        Eigen::Vector3d v = vectors.col(from).normalized();
        int largest = 0;
        for (int a = 1; a < 3; ++a)
            if (std::abs(v(a)) > std::abs(v(largest)) + 1e-12) largest = a;
        if (v(largest) < 0) v = -v;
        for (int a = 0; a < 3; ++a) t.principalAxes[n][a] = v(a) + 0.0; // no -0 in the files
    }
    const double zero = std::max(floor, t.asymmetry) * diagonal;
    if (t.principal[2] > zero) t.anisotropy = t.principal[0] / t.principal[2];
    return t;
}

void writeTensorKeys(Json& j, const PermeabilityTensor& t)
{
    j["permeability"] = t.meanDiagonal;
    j["permeabilityMilliDarcy"] = milliDarcy(t.meanDiagonal);
    Json tensor = Json::array(), values = Json::array(), axesOfPrincipal = Json::array();
    for (int i = 0; i < 3; ++i) tensor.push_back({t.k[i][0], t.k[i][1], t.k[i][2]});
    for (int n = 0; n < 3; ++n) {
        values.push_back(t.principal[n]);
        axesOfPrincipal.push_back({t.principalAxes[n][0], t.principalAxes[n][1], t.principalAxes[n][2]});
    }
    j["tensor"] = tensor;
    j["tensorConvention"] = tensorConvention;
    j["principal"] = {{"values", values}, {"axes", axesOfPrincipal}};
    if (t.anisotropy) j["anisotropy"] = *t.anisotropy;
    else j["anisotropy"] = nullptr;
    j["asymmetry"] = t.asymmetry;
}

std::vector<std::string> tensorLogLines(const PermeabilityTensor& t)
{
    const auto vector = [](const std::array<double, 3>& v, int digits) {
        return "(" + formatNumber(v[0], digits) + " " + formatNumber(v[1], digits) + " " + formatNumber(v[2], digits) + ")";
    };
    std::vector<std::string> lines;
    lines.push_back("permeability tensor [m^2], " + std::string(tensorConvention) + ":");
    for (int i = 0; i < 3; ++i) lines.push_back("  " + std::string(axisNames.name(i)) + "  " + vector(t.k[i], 5));
    for (int n = 0; n < 3; ++n)
        lines.push_back("principal value " + formatNumber(t.principal[n], 5) + " m^2 along " + vector(t.principalAxes[n], 4));
    lines.push_back("anisotropy " +
                    (t.anisotropy ? formatNumber(*t.anisotropy, 4) : std::string("unbounded (no flow along the last principal axis)")) +
                    ", asymmetry " + formatNumber(t.asymmetry, 3) + "; permeability (the mean of the diagonal) " +
                    formatNumber(t.meanDiagonal, 5) + " m^2 (" + formatNumber(milliDarcy(t.meanDiagonal), 5) + " mD)");
    return lines;
}

} // namespace packfoam
