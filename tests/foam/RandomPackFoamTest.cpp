// A small hand-made random pack (10 non-overlapping spheres, walled box, pressure drive): it
// meshes cleanly (one region, checkMesh OK), converges, and serial and 2-rank parallel runs
// give the same k; the VTK export writes files. Needs OpenFOAM (label foam).
#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/foam/FoamPermeability.hpp"
#include "packfoam/foam/FoamRunner.hpp"
#include "packfoam/foam/PoreMesh.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

using namespace packfoam;
using namespace packfoam::foam;
namespace fs = std::filesystem;

namespace {

const char* packingCsv = R"(# packFoam packing 1
# domain: 1e-3 1e-3 1e-3
# periodic: false false false
# count: 10
x,y,z,r
0.5295e-3,0.4133e-3,0.5693e-3,0.1467e-3
0.2339e-3,0.2019e-3,0.7067e-3,0.1738e-3
0.3237e-3,0.8290e-3,0.4803e-3,0.1482e-3
0.7270e-3,0.6283e-3,0.7524e-3,0.1803e-3
0.2677e-3,0.2900e-3,0.3367e-3,0.1915e-3
0.7848e-3,0.5994e-3,0.3046e-3,0.1899e-3
0.2118e-3,0.7336e-3,0.8233e-3,0.1499e-3
0.6431e-3,0.2128e-3,0.2359e-3,0.1795e-3
0.6796e-3,0.2666e-3,0.8217e-3,0.1525e-3
0.4227e-3,0.7469e-3,0.1965e-3,0.1486e-3
)";

} // namespace

TEST(RandomPackFoam, MeshesCleanlyAndParallelMatchesSerial)
{
    if (!openFoamAvailable({"blockMesh", "snappyHexMesh", "checkMesh", "simpleFoam", "decomposePar", "reconstructPar",
                            "mpirun", "foamToVTK"}))
        GTEST_SKIP() << "OpenFOAM (and OpenMPI) executables are not on PATH; " << openFoamInstallHint;
    const fs::path dir = fs::temp_directory_path() / ("packfoam-random-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    writeTextFile(dir / "constant" / "packing.csv", packingCsv);
    writeTextFile(dir / "system" / "poreMeshDict", "flowDirection z;\nsides wall;\nbackground 16;\nsurfaceLevel (1 1);\n");

    PoreMeshOptions options;
    options.caseOptions.caseDir = dir;
    options.run = true;
    options.exports = {"vtk"};
    poreMesh(options);
    const Json mesh = readJson(dir / "postProcessing" / "poreMesh" / "mesh.json");
    EXPECT_EQ(mesh["regions"].get<int>(), 1);
    EXPECT_EQ(mesh["checkMesh"].get<std::string>(), "Mesh OK");
    EXPECT_LT(std::abs(mesh["lostFraction"].get<double>()), 0.02);
    bool vtkFiles = false;
    if (fs::is_directory(dir / "VTK"))
        for (const auto& e : fs::recursive_directory_iterator(dir / "VTK"))
            vtkFiles = vtkFiles || (e.is_regular_file() && e.file_size() > 0);
    EXPECT_TRUE(vtkFiles) << "foamToVTK wrote nothing under VTK/";

    runSimpleFoam(dir, 1);
    const Json serial = computeFoamPermeability(dir);
    EXPECT_TRUE(serial["converged"].get<bool>());
    runSimpleFoam(dir, 2);
    const Json parallel = computeFoamPermeability(dir);
    EXPECT_TRUE(parallel["converged"].get<bool>());
    const double ks = serial["permeability"].get<double>(), kp = parallel["permeability"].get<double>();
    std::cout << "serial k " << ks << " m^2 in " << serial["wallTime"] << " s, parallel (2) k " << kp << " m^2 in "
              << parallel["wallTime"] << " s, " << serial["cells"] << " cells\n";
    // The same mesh and iterations: only the order of floating-point sums differs, and the
    // stopping point may shift by a few iterations of a flow rate changing by < 1e-6 each.
    EXPECT_NEAR(kp / ks, 1.0, 1e-4);
    // Kozeny-Carman (porosity 0.8, Sauter diameter ~0.33 mm) gives k of order 1e-9 m^2: a sanity band.
    EXPECT_GT(ks, 1e-10);
    EXPECT_LT(ks, 1e-7);
    fs::remove_all(dir);
}
