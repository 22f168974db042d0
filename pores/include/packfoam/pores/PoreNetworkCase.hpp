// poreNetwork's library side: reads constant/packing.csv and the optional
// system/poreNetworkDict, builds the network and writes postProcessing/poreNetwork/.
#pragma once

#include "packfoam/core/AppArgs.hpp"
#include "packfoam/core/Dictionary.hpp"

#include <filesystem>

namespace packfoam::pores {

struct PoreNetworkSettings {
    std::filesystem::path packing = "constant/packing.csv";
    int flowAxis = 2;
    double contactTolerance = 1e-5;
};

/// Reads a poreNetworkDict (keys documented beside the code); errors name file:line.
PoreNetworkSettings readPoreNetworkSettings(const Dictionary& dict);

/// The app: -case DIR [-dict FILE]; writes network.json and permeability.json.
void runPoreNetwork(const CaseOptions& options);

} // namespace packfoam::pores
