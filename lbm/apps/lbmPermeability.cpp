// lbmPermeability: Darcy permeability of a sphere packing with a D3Q19 lattice Boltzmann solver.
#include "packfoam/core/AppArgs.hpp"
#include "packfoam/lbm/Permeability.hpp"

int main(int argc, char** argv)
{
    CLI::App app{"lbmPermeability: Darcy permeability of a packing with a D3Q19 lattice Boltzmann solver (TRT or BGK).\n"
                 "Reads <case>/system/lbmDict and constant/packing.csv; writes "
                 "postProcessing/lbmPermeability/{permeability.json,fields.vti}.",
                 "lbmPermeability"};
    packfoam::CaseOptions options;
    packfoam::addCaseOptions(app, options);
    return packfoam::runApp(app, argc, argv, [&] { packfoam::lbm::runLbmPermeability(options); });
}
