// The reference kernel: plain dense D3Q19 on all cells (solid cells skipped), two lattices,
// collide then push with halfway bounce-back (Ladd 1994) — written to be obviously correct.
#include "packfoam/lbm/Kernel.hpp"

#include <cmath>

namespace packfoam::lbm {

namespace {

class ReferenceKernel final : public Kernel {
public:
    ReferenceKernel(const LatticeGeometry& g, const CollisionParameters<double>& p)
        : g_(g), p_(p), f_(19 * g.cellCount(), 0.0), next_(19 * g.cellCount(), 0.0)
    {
    }

    void advance(long steps) override
    {
        steps += steps % 2;
        for (long s = 0; s < steps; ++s) step();
    }

    FlowMoments moments() const override
    {
        FlowMoments m;
        forEachFluid([&](std::size_t, const std::array<double, 19>& d) {
            double rhoDev;
            std::array<double, 3> u;
            computeMoments(d, p_.force, rhoDev, u);
            const double rho = 1 + rhoDev;
            for (int a = 0; a < 3; ++a) m.momentum[a] += rho * u[a];
            const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            m.sumSpeed += speed;
            m.maxSpeed = std::max(m.maxSpeed, speed);
            if (!std::isfinite(speed) || !std::isfinite(rhoDev)) m.finite = false;
        });
        return m;
    }

    void fields(std::vector<double>& velocity, std::vector<double>& density) const override
    {
        velocity.clear();
        density.clear();
        forEachFluid([&](std::size_t, const std::array<double, 19>& d) {
            double rhoDev;
            std::array<double, 3> u;
            computeMoments(d, p_.force, rhoDev, u);
            velocity.insert(velocity.end(), u.begin(), u.end());
            density.push_back(1 + rhoDev);
        });
    }

    std::size_t nodeCount() const override { return g_.fluidCount(); }
    double bytesPerNode() const override
    {
        return 2.0 * 19 * sizeof(double) * static_cast<double>(g_.cellCount()) / static_cast<double>(nodeCount());
    }

private:
    template <class Visit>
    void forEachFluid(Visit&& visit) const
    {
        const std::size_t n = g_.cellCount();
        for (std::size_t c = 0; c < n; ++c) {
            if (g_.solid[c]) continue;
            std::array<double, 19> d;
            for (int q = 0; q < 19; ++q) d[q] = f_[q * n + c];
            visit(c, d);
        }
    }

    void step()
    {
        const std::size_t n = g_.cellCount();
        for (int k = 0; k < g_.cells[2]; ++k)
            for (int j = 0; j < g_.cells[1]; ++j)
                for (int i = 0; i < g_.cells[0]; ++i) {
                    const std::size_t c = g_.index(i, j, k);
                    if (g_.solid[c]) continue;
                    std::array<double, 19> d;
                    for (int q = 0; q < 19; ++q) d[q] = f_[q * n + c];
                    collideTrt(d, p_);
                    for (int q = 0; q < 19; ++q) {
                        const auto m = g_.neighbour(i, j, k, D3Q19::c[q]);
                        if (m && !g_.solid[*m])
                            next_[q * n + *m] = d[q];                       // stream to x + c_q
                        else
                            next_[D3Q19::opposite(q) * n + c] = d[q];       // halfway bounce-back
                    }
                }
        f_.swap(next_);
    }

    LatticeGeometry g_;
    CollisionParameters<double> p_;
    std::vector<double> f_;    ///< f_q - w_q at [q * cells + cell]
    std::vector<double> next_;
};

} // namespace

std::unique_ptr<Kernel> makeReferenceKernel(const LatticeGeometry& geometry, const CollisionParameters<double>& p)
{
    return std::make_unique<ReferenceKernel>(geometry, p);
}

} // namespace packfoam::lbm
