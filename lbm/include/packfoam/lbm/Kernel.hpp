// Time stepping of the lattice: the interface shared by the plain dense reference kernel
// (two lattices, collide then push) and the fast sparse AA-pattern kernel (Bailey et al. 2009),
// both instantiated with every collision operator of Collision.hpp (TRT, BGK), with Guo forcing,
// halfway or interpolated bounce-back (Bouzidi et al. 2001) and density planes; plus the state
// in a fixed order for checkpoints.
#pragma once

#include "packfoam/lbm/Collision.hpp"
#include "packfoam/lbm/Lattice.hpp"

#include <array>
#include <cstddef>
#include <memory>
#include <vector>

namespace packfoam::lbm {

/// Sums over the fluid nodes of the current (streamed) state.
struct FlowMoments {
    std::array<double, 3> momentum{0, 0, 0}; ///< sum of rho u, u = (sum f c + F/2)/rho
    double sumSpeed = 0;                     ///< sum of |u|
    double maxSpeed = 0;                     ///< largest |u|
    bool finite = true;                      ///< false if any population is NaN or infinite
};

/// A lattice Boltzmann time stepper. Steps are taken in pairs (the AA pattern's even and odd
/// half-steps); after advance() every kernel holds the same state f(x, t).
class Kernel {
public:
    virtual ~Kernel() = default;
    /// Advances by `steps` time steps (rounded up to an even number).
    virtual void advance(long steps) = 0;
    virtual FlowMoments moments() const = 0;
    /// Velocity (3 per node) and density of every fluid node, nodes in cell order.
    virtual void fields(std::vector<double>& velocity, std::vector<double>& density) const = 0;
    /// The populations f_q - w_q of every fluid node, q-major: [q * nodes + node], nodes in
    /// cell order. The same for every kernel; a checkpoint.
    virtual std::vector<double> state() const = 0;
    /// Restores a state() of a kernel on the same lattice; InputError if its size differs.
    virtual void setState(const std::vector<double>& state) = 0;
    /// Every fluid node at rest with density 1 + deviation[node] (nodes in cell order, as
    /// state()): f_q - w_q = w_q deviation. The start of a pressure-driven run, at 8 B a node.
    virtual void setAtRest(const std::vector<double>& deviation) = 0;
    virtual std::size_t nodeCount() const = 0;
    /// Bytes of memory per fluid node (populations, neighbour slots and padding).
    virtual double bytesPerNode() const = 0;
    /// Passes over the populations in memory per two time steps (2: one per step; 1: an even
    /// and an odd half-step fused into one sweep). Set by the last advance().
    virtual int sweepsPerStepPair() const { return 2; }
    /// Seconds this rank has spent exchanging populations with its neighbours (copying them
    /// out and in and waiting for them), all advance() calls together; 0 on one rank.
    virtual double exchangeSeconds() const { return 0; }
};

/// Throws InputError unless state holds 19 values for each of `nodes` nodes.
void checkStateSize(const std::vector<double>& state, std::size_t nodes);

/// The obviously correct kernel: dense arrays over all cells, double, collide then push, with
/// the node form of the `collision` operator, its rates made from `settings`.
std::unique_ptr<Kernel> makeReferenceKernel(const LatticeGeometry& geometry, CollisionModel collision,
                                            const CollisionSettings& settings);

/// The fast kernel: fluid nodes only, AA pattern in place, structure of arrays with padded
/// strides, OpenMP, the vector form of the `collision` operator. `R` is float or double;
/// populations are stored as f_i - w_i. `fuse`: take each even and odd half-step in one sweep
/// where the lattice is long enough (the same result; false only to compare the two).
template <class R>
std::unique_ptr<Kernel> makeAaKernel(const SparseLattice& lattice, CollisionModel collision,
                                     const CollisionSettings& settings, bool fuse = true);

} // namespace packfoam::lbm
