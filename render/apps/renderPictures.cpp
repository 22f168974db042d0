// renderPictures: the reports' pictures, drawn with VTK off screen. It needs an X display (Debian's
// VTK draws through X11): the reports run it under xvfb-run -a when DISPLAY is unset.
//   renderPictures packing  --input constant/packing.csv --output packing.png [--size 1200x900]
//   renderPictures velocity --input postProcessing/lbmPermeability/fields.vti --flow z --output velocity.png
//   (a parallel run's fields.pvti likewise)
#include "packfoam/core/AppArgs.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"
#include "packfoam/render/Pictures.hpp"

int main(int argc, char** argv)
{
    CLI::App app{"renderPictures: a packing's spheres coloured by radius, or the velocity magnitude on the middle plane "
                 "of an LBM fields .vti or .pvti, as a PNG. Needs a display; run it under 'xvfb-run -a' without one.",
                 "renderPictures"};
    app.require_subcommand(1);
    std::string input, output, size = "1200x900", flow = "x";
    CLI::App* packing = app.add_subcommand("packing", "spheres of a packing.csv coloured by radius");
    CLI::App* velocity = app.add_subcommand("velocity", "|u| / U_Darcy on the middle plane of a fields .vti or .pvti");
    for (CLI::App* sub : {packing, velocity}) {
        sub->add_option("--input", input, "packing.csv, or fields.vti or fields.pvti")->required();
        sub->add_option("--output", output, "the PNG to write")->required();
        sub->add_option("--size", size, "WIDTHxHEIGHT in pixels (default 1200x900)");
    }
    velocity->add_option("--flow", flow, "the flow axis: x, y or z")->check(CLI::IsMember({"x", "y", "z"}));
    return packfoam::runApp(app, argc, argv, [&] {
        const auto pictureSize = packfoam::render::parsePictureSize(size);
        if (packing->parsed()) packfoam::render::drawPacking(packfoam::readPackingCsv(input), output, pictureSize);
        else packfoam::render::drawVelocitySlice(packfoam::render::readVelocitySlice(input, flow[0] - 'x'), output, pictureSize);
        packfoam::info("renderPictures: wrote " + output);
    });
}
