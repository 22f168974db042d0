// VTK XML writers (.vtp sphere centres, .vti cell fields, .vti pieces and the .pvti joining them)
// with appended raw binary data: each array is a UInt64 byte count followed by its little-endian
// values (Kitware, "VTK File Formats", XML formats, header_type UInt64; the parallel formats).
#include "packfoam/core/VtkWriter.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

namespace packfoam {

namespace {

/// The appended-data block: arrays are packed one after another, each with its byte count.
class AppendedData {
public:
    /// Adds one array and returns its offset (bytes from the character after the '_').
    template <class T>
    std::uint64_t add(const std::vector<T>& values)
    {
        const std::uint64_t offset = bytes_.size();
        const std::uint64_t count = values.size() * sizeof(T);
        put(count);
        for (const T& v : values) put(v);
        return offset;
    }

    const std::string& bytes() const { return bytes_; }

private:
    template <class T>
    void put(T value)
    {
        char raw[sizeof(T)];
        std::memcpy(raw, &value, sizeof(T));
        if constexpr (std::endian::native == std::endian::big) std::reverse(raw, raw + sizeof(T));
        bytes_.append(raw, sizeof(T));
    }

    std::string bytes_;
};

std::string xmlEscape(const std::string& s)
{
    std::string out;
    for (char c : s) {
        switch (c) {
        case '&': out += "&amp;"; break;
        case '<': out += "&lt;"; break;
        case '>': out += "&gt;"; break;
        case '"': out += "&quot;"; break;
        default: out += c;
        }
    }
    return out;
}

/// Shortest text that reads back as the same double.
std::string formatDouble(double v)
{
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
    return std::string(buffer, result.ptr);
}

template <class T>
constexpr const char* vtkTypeName()
{
    if constexpr (std::is_same_v<T, std::uint8_t>) return "UInt8";
    else if constexpr (std::is_same_v<T, float>) return "Float32";
    else if constexpr (std::is_same_v<T, double>) return "Float64";
    else if constexpr (std::is_same_v<T, std::int64_t>) return "Int64";
}

/// One <DataArray .../> line referring to the appended block.
template <class T>
std::string dataArrayTag(const std::string& name, int components, std::uint64_t offset)
{
    std::ostringstream s;
    s << "        <DataArray type=\"" << vtkTypeName<T>() << "\"";
    if (!name.empty()) s << " Name=\"" << xmlEscape(name) << "\"";
    s << " NumberOfComponents=\"" << components << "\" format=\"appended\" offset=\"" << offset
      << "\"/>\n";
    return s.str();
}

void writeVtkFile(const std::filesystem::path& file, const std::string& xmlHead,
                  const AppendedData& data)
{
    writeFileAtomically(file, [&](std::ostream& os) {
        os << xmlHead << "  <AppendedData encoding=\"raw\">\n   _";
        os.write(data.bytes().data(), static_cast<std::streamsize>(data.bytes().size()));
        os << "\n  </AppendedData>\n</VTKFile>\n";
    });
}

std::string fileHeader(const char* type)
{
    return std::string("<?xml version=\"1.0\"?>\n<VTKFile type=\"") + type +
           "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
}

/// Throws InputError for an image with a dimension < 1, a spacing that is not > 0 or a
/// non-finite origin.
void checkImageGeometry(const std::string& where, const std::array<int, 3>& cells, const Vec3& spacing, const Vec3& origin)
{
    for (int d = 0; d < 3; ++d) {
        if (cells[d] < 1)
            throw InputError(where + "ImageData dimension " + std::to_string(d) + " is " +
                             std::to_string(cells[d]) + " cells; at least 1 is required.");
        if (!std::isfinite(spacing[d]) || !(spacing[d] > 0))
            throw InputError(where + "ImageData spacing " + std::to_string(d) + " is " +
                             formatDouble(spacing[d]) + "; a finite spacing > 0 is required.");
        if (!std::isfinite(origin[d]))
            throw InputError(where + "ImageData origin " + std::to_string(d) + " is " +
                             formatDouble(origin[d]) + "; a finite origin is required.");
    }
}

/// Throws InputError for an array without a name, a name used twice or components < 1.
void checkArrayNames(const std::string& where, const std::vector<VtkArray>& cellData)
{
    std::set<std::string> names;
    for (const VtkArray& a : cellData) {
        if (a.name.empty())
            throw InputError(where + "a cell-data array has an empty name; give every array a name.");
        if (!names.insert(a.name).second)
            throw InputError(where + "cell-data array name \"" + a.name +
                             "\" is used twice; array names must be unique.");
        if (a.components < 1)
            throw InputError(where + "cell-data array \"" + a.name + "\" has " +
                             std::to_string(a.components) + " components; at least 1 is required.");
    }
}

/// "x0 x1 y0 y1 z0 z1": the point extent of the cells [offset, offset + cells).
std::string extentText(const std::array<int, 3>& offset, const std::array<int, 3>& cells)
{
    std::string s;
    for (int d = 0; d < 3; ++d)
        s += (d ? " " : "") + std::to_string(offset[d]) + " " + std::to_string(offset[d] + cells[d]);
    return s;
}

/// ` Origin="..." Spacing="..."`.
std::string geometryAttributes(const Vec3& spacing, const Vec3& origin)
{
    return " Origin=\"" + formatDouble(origin.x) + " " + formatDouble(origin.y) + " " + formatDouble(origin.z) +
           "\" Spacing=\"" + formatDouble(spacing.x) + " " + formatDouble(spacing.y) + " " + formatDouble(spacing.z) + "\"";
}

/// ` Scalars="..." Vectors="..."`: the first array of one and of three components, where there is one.
std::string activeAttributes(const std::vector<VtkArray>& cellData)
{
    std::string firstScalar, firstVector;
    for (const VtkArray& a : cellData) {
        if (a.components == 1 && firstScalar.empty()) firstScalar = a.name;
        if (a.components == 3 && firstVector.empty()) firstVector = a.name;
    }
    std::string s;
    if (!firstScalar.empty()) s += " Scalars=\"" + xmlEscape(firstScalar) + "\"";
    if (!firstVector.empty()) s += " Vectors=\"" + xmlEscape(firstVector) + "\"";
    return s;
}

} // namespace

void writeVtpSpheres(const std::filesystem::path& file, const Packing& packing)
{
    const std::size_t n = packing.spheres.size();
    std::vector<double> points, radius, diameter;
    std::vector<std::int64_t> connectivity, offsets;
    points.reserve(3 * n);
    radius.reserve(n);
    diameter.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
        const Sphere& s = packing.spheres[i];
        const Vec3& c = s.centre;
        if (!std::isfinite(c.x) || !std::isfinite(c.y) || !std::isfinite(c.z) ||
            !std::isfinite(s.radius) || !(s.radius > 0))
            throw InputError(file.string() + ": sphere " + std::to_string(i) + " has centre (" +
                             formatDouble(c.x) + " " + formatDouble(c.y) + " " +
                             formatDouble(c.z) + ") and radius " + formatDouble(s.radius) +
                             "; a finite centre and a radius > 0 are required. Check the "
                             "packing that was passed in.");
        points.insert(points.end(), {c.x, c.y, c.z});
        radius.push_back(s.radius);
        diameter.push_back(2 * s.radius);
        connectivity.push_back(static_cast<std::int64_t>(i));
        offsets.push_back(static_cast<std::int64_t>(i + 1));
    }

    AppendedData data;
    std::ostringstream xml;
    xml << fileHeader("PolyData") << "  <PolyData>\n"
        << "    <Piece NumberOfPoints=\"" << n << "\" NumberOfVerts=\"" << n
        << "\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n"
        << "      <PointData Scalars=\"radius\">\n"
        << dataArrayTag<double>("radius", 1, data.add(radius))
        << dataArrayTag<double>("diameter", 1, data.add(diameter)) << "      </PointData>\n"
        << "      <Points>\n"
        << dataArrayTag<double>("Points", 3, data.add(points)) << "      </Points>\n"
        << "      <Verts>\n"
        << dataArrayTag<std::int64_t>("connectivity", 1, data.add(connectivity))
        << dataArrayTag<std::int64_t>("offsets", 1, data.add(offsets)) << "      </Verts>\n"
        << "    </Piece>\n  </PolyData>\n";
    writeVtkFile(file, xml.str(), data);
}

void writeVti(const std::filesystem::path& file, std::array<int, 3> cells, Vec3 spacing,
              Vec3 origin, const std::vector<VtkArray>& cellData)
{
    writeVtiPiece(file, cells, {0, 0, 0}, spacing, origin, cellData);
}

void writeVtiPiece(const std::filesystem::path& file, std::array<int, 3> cells, std::array<int, 3> offset,
                   Vec3 spacing, Vec3 origin, const std::vector<VtkArray>& cellData)
{
    const auto where = file.string() + ": ";
    checkImageGeometry(where, cells, spacing, origin);
    std::uint64_t nCells = 1;
    for (int d = 0; d < 3; ++d) {
        if (offset[d] < 0)
            throw InputError(where + "ImageData piece offset " + std::to_string(d) + " is " +
                             std::to_string(offset[d]) + " cells; an offset >= 0 is required.");
        nCells *= static_cast<std::uint64_t>(cells[d]);
    }
    checkArrayNames(where, cellData);

    AppendedData data;
    std::string tags;
    for (const VtkArray& a : cellData) {
        const std::uint64_t expected = nCells * static_cast<std::uint64_t>(a.components);
        std::visit(
            [&](const auto& values) {
                using T = typename std::decay_t<decltype(values)>::value_type;
                if (values.size() != expected)
                    throw InputError(where + "cell-data array \"" + a.name + "\" has " +
                                     std::to_string(values.size()) + " values; " +
                                     std::to_string(cells[0]) + "x" + std::to_string(cells[1]) +
                                     "x" + std::to_string(cells[2]) + " cells with " +
                                     std::to_string(a.components) + " components need " +
                                     std::to_string(expected) + ".");
                tags += dataArrayTag<T>(a.name, a.components, data.add(values));
            },
            a.data);
    }

    std::ostringstream xml;
    const std::string extent = extentText(offset, cells);
    xml << fileHeader("ImageData") << "  <ImageData WholeExtent=\"" << extent << "\""
        << geometryAttributes(spacing, origin) << ">\n"
        << "    <Piece Extent=\"" << extent << "\">\n      <CellData" << activeAttributes(cellData)
        << ">\n" << tags << "      </CellData>\n    </Piece>\n  </ImageData>\n";
    writeVtkFile(file, xml.str(), data);
}

void writePvti(const std::filesystem::path& file, std::array<int, 3> wholeCells, Vec3 spacing, Vec3 origin,
               const std::vector<VtkArray>& cellData, const std::vector<VtiPiece>& pieces)
{
    const auto where = file.string() + ": ";
    checkImageGeometry(where, wholeCells, spacing, origin);
    checkArrayNames(where, cellData);
    const auto describe = [](const VtiPiece& p) {
        return "piece " + p.source + " (extent " + extentText(p.offset, p.cells) + ")";
    };
    std::uint64_t covered = 0;
    for (std::size_t i = 0; i < pieces.size(); ++i) {
        const VtiPiece& p = pieces[i];
        if (p.source.empty() || std::filesystem::path(p.source).is_absolute())
            throw InputError(where + "piece " + std::to_string(i) + " has source \"" + p.source +
                             "\"; give the piece's file relative to the folder of the .pvti.");
        std::uint64_t n = 1;
        for (int d = 0; d < 3; ++d) {
            if (p.cells[d] < 1 || p.offset[d] < 0 || p.offset[d] + p.cells[d] > wholeCells[d])
                throw InputError(where + describe(p) + " is not inside the whole extent " +
                                 extentText({0, 0, 0}, wholeCells) + " with at least one cell along each axis.");
            n *= static_cast<std::uint64_t>(p.cells[d]);
        }
        covered += n;
        for (std::size_t j = 0; j < i; ++j) {
            const VtiPiece& q = pieces[j];
            bool overlap = true;
            for (int d = 0; d < 3; ++d)
                overlap = overlap && p.offset[d] < q.offset[d] + q.cells[d] && q.offset[d] < p.offset[d] + p.cells[d];
            if (overlap) throw InputError(where + describe(p) + " overlaps " + describe(q) + "; pieces must not share cells.");
        }
    }
    const std::uint64_t whole = static_cast<std::uint64_t>(wholeCells[0]) * static_cast<std::uint64_t>(wholeCells[1]) *
                                static_cast<std::uint64_t>(wholeCells[2]);
    if (covered != whole)
        throw InputError(where + "the " + std::to_string(pieces.size()) + " pieces hold " + std::to_string(covered) +
                         " cells of the whole image's " + std::to_string(whole) + "; they must cover it.");

    std::ostringstream xml;
    xml << fileHeader("PImageData") << "  <PImageData WholeExtent=\"" << extentText({0, 0, 0}, wholeCells)
        << "\" GhostLevel=\"0\"" << geometryAttributes(spacing, origin) << ">\n"
        << "    <PCellData" << activeAttributes(cellData) << ">\n";
    for (const VtkArray& a : cellData)
        std::visit(
            [&](const auto& values) {
                using T = typename std::decay_t<decltype(values)>::value_type;
                xml << "      <PDataArray type=\"" << vtkTypeName<T>() << "\" Name=\"" << xmlEscape(a.name)
                    << "\" NumberOfComponents=\"" << a.components << "\"/>\n";
            },
            a.data);
    xml << "    </PCellData>\n";
    for (const VtiPiece& p : pieces)
        xml << "    <Piece Extent=\"" << extentText(p.offset, p.cells) << "\" Source=\"" << xmlEscape(p.source)
            << "\"/>\n";
    xml << "  </PImageData>\n</VTKFile>\n";
    writeFileAtomically(file, [&](std::ostream& os) { os << xml.str(); });
}

} // namespace packfoam
