// The reference kernel: plain dense D3Q19 on all cells (solid cells skipped), two lattices,
// collide then push with halfway bounce-back (Ladd 1994), linear interpolated bounce-back
// (Bouzidi, Firdaouss & Lallemand 2001, Eq. 5), central linear interpolation (Ginzburg &
// d'Humieres 2003; under-relaxed in time on links with the wall close to the node) and anti-bounce-back density planes
// (Ginzburg, Verhaeghe & d'Humieres 2008), the collision operator's node form — written to be
// obviously correct.
#include "packfoam/lbm/Kernel.hpp"

#include <cmath>
#include <stdexcept>

namespace packfoam::lbm {

namespace {

template <class Collision>
class ReferenceKernel final : public Kernel {
public:
    using Parameters = typename Collision::template Parameters<double>;

    ReferenceKernel(const LatticeGeometry& g, const Parameters& p)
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

    std::vector<double> state() const override
    {
        std::vector<double> out;
        out.reserve(19 * nodeCount());
        const std::size_t n = g_.cellCount();
        for (int q = 0; q < 19; ++q)
            for (std::size_t c = 0; c < n; ++c)
                if (!g_.solid[c]) out.push_back(f_[q * n + c]);
        return out;
    }

    void setState(const std::vector<double>& state) override
    {
        checkStateSize(state, nodeCount());
        const std::size_t n = g_.cellCount();
        std::size_t at = 0;
        for (int q = 0; q < 19; ++q)
            for (std::size_t c = 0; c < n; ++c)
                if (!g_.solid[c]) f_[q * n + c] = state[at++];
    }

    void setAtRest(const std::vector<double>& deviation) override
    {
        if (deviation.size() != nodeCount()) throw std::logic_error("setAtRest: one density per fluid node");
        const std::size_t n = g_.cellCount();
        for (int q = 0; q < 19; ++q) {
            std::size_t at = 0;
            for (std::size_t c = 0; c < n; ++c)
                if (!g_.solid[c]) f_[q * n + c] = D3Q19::w[q] * deviation[at++];
        }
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
        pre_ = f_; // f(x, t), for the under-relaxed CLI links (Lattice.hpp, cliRelaxedBelow)
        for (std::size_t c = 0; c < n; ++c) { // collide: f_ becomes the post-collision state f*
            if (g_.solid[c]) continue;
            std::array<double, 19> d;
            for (int q = 0; q < 19; ++q) d[q] = f_[q * n + c];
            Collision::apply(d, p_);
            for (int q = 0; q < 19; ++q) f_[q * n + c] = d[q];
        }
        for (int k = 0; k < g_.cells[2]; ++k)
            for (int j = 0; j < g_.cells[1]; ++j)
                for (int i = 0; i < g_.cells[0]; ++i) {
                    const std::size_t c = g_.index(i, j, k);
                    if (g_.solid[c]) continue;
                    next_[c] = f_[c];
                    for (int q = 1; q < 19; ++q) {
                        const int o = D3Q19::opposite(q);
                        const auto m = g_.neighbour(i, j, k, D3Q19::c[q]);
                        if (m && !g_.solid[*m]) {
                            next_[q * n + *m] = f_[q * n + c]; // stream to x + c_q
                            continue;
                        }
                        const BoundaryLink link = g_.boundaryLink(c, q);
                        const double post = f_[q * n + c];
                        double back = post; // halfway bounce-back
                        if (link.kind == BoundaryLink::Kind::Pressure) {
                            back = -post + 2 * D3Q19::w[q] * link.rhoDev; // f_o = -f*_q + 2 w_q rho_w (Stokes)
                        } else if (link.kind == BoundaryLink::Kind::Central) {
                            const auto up = g_.neighbour(i, j, k, D3Q19::c[o]);
                            const double kappa = (1 - 2 * link.delta) / (1 + 2 * link.delta);
                            back = post + kappa * (f_[q * n + *up] - f_[o * n + c]); // CLI
                            if (link.delta < cliRelaxedBelow) back = (1 - cliRelaxation) * back + cliRelaxation * pre_[o * n + c];
                        } else if (link.kind == BoundaryLink::Kind::Extrapolated) {
                            double jq = -0.5 * (D3Q19::c[q][0] * p_.force[0] + D3Q19::c[q][1] * p_.force[1] +
                                                D3Q19::c[q][2] * p_.force[2]); // rho u = j* - F/2
                            for (int r = 1; r < 19; ++r)
                                jq += (D3Q19::c[q][0] * D3Q19::c[r][0] + D3Q19::c[q][1] * D3Q19::c[r][1] +
                                       D3Q19::c[q][2] * D3Q19::c[r][2]) * f_[r * n + c];
                            back = post + (1 / link.delta - 2) * 3 * D3Q19::w[q] * jq;
                        } else if (link.kind == BoundaryLink::Kind::Bouzidi) {
                            const double dl = link.delta;
                            if (dl < 0.5 && link.upstreamFluid) {
                                const auto up = g_.neighbour(i, j, k, D3Q19::c[o]);
                                back = 2 * dl * post + (1 - 2 * dl) * f_[q * n + *up];
                            } else if (dl >= 0.5) {
                                back = post / (2 * dl) + (2 * dl - 1) / (2 * dl) * f_[o * n + c];
                            }
                        }
                        next_[o * n + c] = back;
                    }
                }
        f_.swap(next_);
    }

    LatticeGeometry g_;
    Parameters p_;
    std::vector<double> f_;    ///< f_q - w_q at [q * cells + cell]
    std::vector<double> next_;
    std::vector<double> pre_; ///< the state before this step's collision
};

} // namespace

std::unique_ptr<Kernel> makeReferenceKernel(const LatticeGeometry& geometry, CollisionModel collision,
                                            const CollisionSettings& settings)
{
    return withCollision(collision, [&](auto policy) -> std::unique_ptr<Kernel> {
        using Collision = decltype(policy);
        return std::make_unique<ReferenceKernel<Collision>>(geometry, collisionParameters<Collision>(settings));
    });
}

} // namespace packfoam::lbm
