// surfaceSphere: writes the spheres of constant/packing.csv as one closed STL of icospheres
// (core's sphereMesh, equal volume by default), without periodic images, so that a packing can
// be given to lbmPermeability and poreMesh as a surface (lbmDict / poreMeshDict key surface).
#include "packfoam/core/AppArgs.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/core/Packing.hpp"
#include "packfoam/core/StlWriter.hpp"

int main(int argc, char** argv)
{
    CLI::App app{"surfaceSphere: the spheres of <case>/constant/packing.csv as one closed STL surface (icospheres of\n"
                 "20 * 4^refinement triangles each, no periodic images; each sphere must lie inside the box and\n"
                 "the spheres must not touch). Writes constant/triSurface/solid.stl unless -output says otherwise.",
                 "surfaceSphere"};
    packfoam::CaseOptions options;
    packfoam::addCaseOptions(app, options);
    int refinement = 4;
    std::string output = "constant/triSurface/solid.stl";
    bool inscribed = false;
    app.add_option("--refinement", refinement, "icosphere subdivisions (default 4: 5120 triangles per sphere)")
        ->check(CLI::Range(0, packfoam::maxSphereRefinement));
    app.add_option("--output", output, "the STL file, relative to the case");
    app.add_flag("--inscribed", inscribed, "vertices on the sphere (default: the polyhedron keeps the sphere's volume)");
    return packfoam::runApp(app, argc, argv, [&] {
        using namespace packfoam;
        const Packing packing = readPackingCsv(options.caseDir / "constant" / "packing.csv");
        TriangleMesh surface;
        for (const Sphere& s : packing.spheres) {
            for (int a = 0; a < 3; ++a)
                if (s.centre[a] - s.radius <= 0 || s.centre[a] + s.radius >= packing.box.length[a])
                    throw InputError("surfaceSphere: a sphere at " + std::string(1, char('x' + a)) + " = " +
                                     formatNumber(s.centre[a]) + " with radius " + formatNumber(s.radius) +
                                     " crosses the box face; only spheres inside the box make one closed surface.");
            appendMesh(surface, sphereMesh(s.centre, s.radius, refinement,
                                           inscribed ? SphereFit::inscribed : SphereFit::equalVolume));
        }
        const std::filesystem::path file = options.caseDir / output;
        writeStlBinary(file, surface, "solid");
        info("surfaceSphere: wrote " + file.string() + " (" + std::to_string(packing.spheres.size()) + " spheres, " +
             std::to_string(surface.triangles.size()) + " triangles)");
    });
}
