// The velocity picture: lbmPermeability's fields .vti, or a parallel run's .pvti and its pieces
// (velocityOverDarcyVelocity, solid; written by lbm/src/ResultFiles.cpp), cut at its middle cell
// layer across the plane that holds the flow axis, |u| / U_Darcy per cell with the solid grey,
// drawn flat with the flow left to right.
#include "Scene.hpp"

#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataArray.h>
#include <vtkDataSetMapper.h>
#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkActor.h>
#include <vtkRenderer.h>
#include <vtkInformation.h>
#include <vtkSmartPointer.h>
#include <vtkStreamingDemandDrivenPipeline.h>
#include <vtkXMLImageDataReader.h>
#include <vtkXMLPImageDataReader.h>

#include <cmath>
#include <limits>

namespace packfoam::render {

namespace fs = std::filesystem;

namespace {

constexpr double mm = 1e3;

vtkDataArray* cellArray(vtkImageData* image, const char* name, int components, vtkIdType cells, const fs::path& file)
{
    vtkDataArray* a = image->GetCellData()->GetArray(name);
    if (!a)
        throw InputError(file.string() + " has no cell array '" + name +
                         "'; give the fields that lbmPermeability writes (postProcessing/lbmPermeability/fields.vti, or "
                         "fields.pvti from a parallel run).");
    if (a->GetNumberOfComponents() != components || a->GetNumberOfTuples() != cells)
        throw InputError(file.string() + ": cell array '" + name + "' has " + std::to_string(a->GetNumberOfTuples()) + " x " +
                         std::to_string(a->GetNumberOfComponents()) + " values, expected " + std::to_string(cells) + " x " +
                         std::to_string(components) + ".");
    return a;
}

} // namespace

VelocitySlice readVelocitySlice(const fs::path& fieldsVti, int flowAxis)
{
    if (flowAxis < 0 || flowAxis > 2) throw InputError("flow axis " + std::to_string(flowAxis) + " is not 0 (x), 1 (y) or 2 (z).");
    std::error_code ec;
    if (!fs::is_regular_file(fieldsVti, ec))
        throw IoError(fieldsVti.string() + " does not exist; run lbmPermeability with writeFields true first.");
    // A parallel run's fields.pvti joins the pieces its ranks wrote; either reader reads only the
    // pieces (and of them the cells) of the one layer asked for.
    const bool pieces = fieldsVti.extension() == ".pvti";
    vtkSmartPointer<vtkXMLReader> reader;
    if (pieces) reader = vtkSmartPointer<vtkXMLPImageDataReader>::New();
    else reader = vtkSmartPointer<vtkXMLImageDataReader>::New();
    if (!reader->CanReadFile(fieldsVti.c_str()))
        throw IoError(fieldsVti.string() + (pieces ? " is not a parallel VTK ImageData (.pvti) file VTK can read."
                                                   : " is not a VTK ImageData (.vti) file VTK can read."));
    reader->SetFileName(fieldsVti.c_str());
    reader->UpdateInformation();
    int whole[6];
    reader->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::WHOLE_EXTENT(), whole);
    const int n[3] = {whole[1] - whole[0], whole[3] - whole[2], whole[5] - whole[4]};
    if (n[0] < 1 || n[1] < 1 || n[2] < 1)
        throw InputError(fieldsVti.string() + " holds no cells (" + std::to_string(n[0] + 1) + " x " +
                         std::to_string(n[1] + 1) + " x " + std::to_string(n[2] + 1) + " points).");

    VelocitySlice s;
    s.flowAxis = flowAxis;
    s.verticalAxis = (flowAxis + 1) % 3;
    s.normalAxis = (flowAxis + 2) % 3;
    const int h = s.flowAxis, v = s.verticalAxis, w = s.normalAxis;
    s.layer = n[w] / 2;
    int layer[6];
    std::copy(whole, whole + 6, layer);
    layer[2 * w] = whole[2 * w] + s.layer;
    layer[2 * w + 1] = layer[2 * w] + 1;
    reader->UpdateExtent(layer);
    vtkImageData* image = vtkImageData::SafeDownCast(reader->GetOutputDataObject(0));
    int e[6];
    image->GetExtent(e);
    for (int d = 0; d < 3; ++d)
        if (e[2 * d] > layer[2 * d] || e[2 * d + 1] < layer[2 * d + 1] || e[2 * d + 1] <= e[2 * d])
            throw IoError(fieldsVti.string() + ": the cells of the middle layer " + std::to_string(s.layer) + " along " +
                          std::string(1, char('x' + w)) + " could not be read (VTK read the extent " + std::to_string(e[0]) + " " +
                          std::to_string(e[1]) + " " + std::to_string(e[2]) + " " + std::to_string(e[3]) + " " +
                          std::to_string(e[4]) + " " + std::to_string(e[5]) +
                          (pieces ? "); a piece the .pvti lists is missing or unreadable (VTK's message names it): "
                                    "keep the .pvti with its folder of pieces."
                                  : "); the file is cut short or damaged."));
    const vtkIdType read[3] = {e[1] - e[0], e[3] - e[2], e[5] - e[4]};
    const vtkIdType cells = read[0] * read[1] * read[2];
    vtkDataArray* velocity = cellArray(image, "velocityOverDarcyVelocity", 3, cells, fieldsVti);
    vtkDataArray* solid = cellArray(image, "solid", 1, cells, fieldsVti);
    double spacing[3], origin[3];
    image->GetSpacing(spacing);
    image->GetOrigin(origin);
    s.cells[0] = n[h];
    s.cells[1] = n[v];
    s.spacing[0] = spacing[h];
    s.spacing[1] = spacing[v];
    // The image's origin is the point of index 0, which is the whole extent's first point.
    s.origin[0] = origin[h] + whole[2 * h] * spacing[h];
    s.origin[1] = origin[v] + whole[2 * v] * spacing[v];
    s.position = origin[w] + (whole[2 * w] + s.layer + 0.5) * spacing[w];
    s.speed.assign(std::size_t(s.cells[0]) * s.cells[1], std::numeric_limits<double>::quiet_NaN());
    for (int j = 0; j < s.cells[1]; ++j)
        for (int i = 0; i < s.cells[0]; ++i) {
            int ijk[3]; // in the extent read
            ijk[h] = whole[2 * h] + i - e[2 * h];
            ijk[v] = whole[2 * v] + j - e[2 * v];
            ijk[w] = layer[2 * w] - e[2 * w];
            const vtkIdType c = ijk[0] + read[0] * (ijk[1] + read[1] * ijk[2]);
            if (solid->GetComponent(c, 0) != 0) continue;
            double u[3];
            velocity->GetTuple(c, u);
            const double speed = std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
            s.speed[std::size_t(i) + std::size_t(s.cells[0]) * j] = speed;
            if (std::isfinite(speed)) s.maxSpeed = std::max(s.maxSpeed, speed);
        }
    return s;
}

void drawVelocitySlice(const VelocitySlice& s, const fs::path& png, PictureSize size)
{
    if (s.speed.size() != std::size_t(s.cells[0]) * s.cells[1] || s.speed.empty())
        throw InputError("the velocity slice holds " + std::to_string(s.speed.size()) + " values for " +
                         std::to_string(s.cells[0]) + " x " + std::to_string(s.cells[1]) + " cells.");
    // The plane as a flat image in the picture's x-y: flow along x, the next axis along y.
    vtkNew<vtkImageData> plane;
    plane->SetDimensions(s.cells[0] + 1, s.cells[1] + 1, 1);
    plane->SetSpacing(s.spacing[0] * mm, s.spacing[1] * mm, 1.0);
    plane->SetOrigin(s.origin[0] * mm, s.origin[1] * mm, 0.0);
    vtkNew<vtkDoubleArray> speed;
    speed->SetName("speed");
    speed->SetNumberOfValues(vtkIdType(s.speed.size()));
    for (std::size_t c = 0; c < s.speed.size(); ++c) speed->SetValue(vtkIdType(c), s.speed[c]);
    plane->GetCellData()->SetScalars(speed);

    const auto colours = detail::speedMap(0.0, s.maxSpeed);
    vtkNew<vtkDataSetMapper> mapper;
    mapper->SetInputData(plane);
    mapper->SetLookupTable(colours);
    mapper->UseLookupTableScalarRangeOn();
    mapper->SetScalarModeToUseCellData();
    mapper->ScalarVisibilityOn();
    vtkNew<vtkActor> actor;
    actor->SetMapper(mapper);

    auto renderer = detail::whiteRenderer();
    renderer->AddActor(actor);
    const char* axes = "xyz";
    const std::string title = std::string("velocity magnitude, flow along +") + axes[s.flowAxis] +
                              " (left to right)\nmiddle plane " + axes[s.normalAxis] + " = " +
                              formatNumber(s.position * mm, 4) + " mm; " + axes[s.flowAxis] + " across, " +
                              axes[s.verticalAxis] + " up; solid grey";
    detail::addTitleAndBar(renderer, title, colours, "|u| / U_Darcy");

    // Flat, seen along -z of the picture's plane; the image sits left of the colour bar.
    vtkCamera* camera = renderer->GetActiveCamera();
    camera->ParallelProjectionOn();
    camera->SetFocalPoint(0, 0, 0);
    camera->SetPosition(0, 0, 1);
    camera->SetViewUp(0, 1, 0);
    renderer->ResetCamera();
    const double width = s.cells[0] * s.spacing[0] * mm, height = s.cells[1] * s.spacing[1] * mm;
    const double aspect = 0.8 * double(size.width) / double(size.height); // the part left of the bar
    camera->SetParallelScale(0.5 * std::max(height, width / aspect) / 0.82);
    camera->SetWindowCenter(0.10, 0.08); // left of the bar, below the title
    renderer->ResetCameraClippingRange();
    detail::writePicture(renderer, size, png);
}

} // namespace packfoam::render
