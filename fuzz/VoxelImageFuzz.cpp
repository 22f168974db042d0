// Fuzz target: readVoxelImage on voxel images, VTK XML ImageData (.vti), MetaImage with its
// data in the header file (.mha, ElementDataFile = LOCAL), TIFF stacks (libtiff) and raw bytes
// (dims taken from the first three bytes). Seeds: voxels.vti as packSpheres writes it, a .mha, a .tif, raw images.
#include "FuzzSupport.hpp"

#include "packfoam/core/VoxelImage.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size)
{
    using namespace packfoam;
    VoxelImageOptions options;
    options.voxelSize = 1e-5;
    options.labels.solidAbove = 0;
    const auto vti = fuzz::writeInput("voxels.vti", data, size);
    fuzz::expectAnswerOrRefusal([&] { (void)readVoxelImage(vti, options); });
    const auto mha = fuzz::writeInput("voxels.mha", data, size);
    fuzz::expectAnswerOrRefusal([&] { (void)readVoxelImage(mha, options); });
    const auto tif = fuzz::writeInput("voxels.tif", data, size);
    fuzz::expectAnswerOrRefusal([&] { (void)readVoxelImage(tif, options); });
    if (size >= 3) {
        const std::array<int, 3> dims{1 + data[0] % 16, 1 + data[1] % 16, 1 + data[2] % 16};
        const auto raw = fuzz::writeInput("voxels.raw", data + 3, size - 3);
        VoxelImageOptions rawOptions = options;
        rawOptions.raw.cells = dims;
        fuzz::expectAnswerOrRefusal([&] { (void)readVoxelImage(raw, rawOptions); });
    }
    return 0;
}
