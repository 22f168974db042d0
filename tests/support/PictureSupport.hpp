// Reading a PNG back for the picture tests (VTK's vtkPNGReader; reading needs no display): its
// size and a count of the pixels of a kind.
#pragma once

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>

#include <cstdint>
#include <filesystem>
#include <array>
#include <functional>
#include <vector>

namespace packfoam::test {

struct Picture {
    int width = 0, height = 0;
    std::vector<std::array<int, 3>> pixels; ///< RGB, 0-255

    /// Pixels for which `kind(r, g, b)` holds.
    std::size_t count(const std::function<bool(int, int, int)>& kind) const
    {
        std::size_t n = 0;
        for (const auto& p : pixels)
            if (kind(p[0], p[1], p[2])) ++n;
        return n;
    }
};

/// The PNG's pixels; width 0 when VTK cannot read it.
inline Picture readPicture(const std::filesystem::path& png)
{
    Picture picture;
    vtkNew<vtkPNGReader> reader;
    if (!reader->CanReadFile(png.c_str())) return picture;
    reader->SetFileName(png.c_str());
    reader->Update();
    vtkImageData* image = reader->GetOutput();
    int dims[3];
    image->GetDimensions(dims);
    const int components = image->GetNumberOfScalarComponents();
    if (components < 3) return picture;
    picture.width = dims[0];
    picture.height = dims[1];
    for (int j = 0; j < dims[1]; ++j)
        for (int i = 0; i < dims[0]; ++i) {
            const auto* p = static_cast<const std::uint8_t*>(image->GetScalarPointer(i, j, 0));
            picture.pixels.push_back({p[0], p[1], p[2]});
        }
    return picture;
}

} // namespace packfoam::test
