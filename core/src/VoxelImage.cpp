// Voxel images read into a solid/fluid grid and written for other tools. MetaImage follows
// Kitware's MetaIO documentation (itk.org/Wiki/ITK/MetaIO/Documentation: "Key = Value" lines,
// ElementDataFile last, HeaderSize -1 for data at the end of its file); TIFF pages are decoded by
// libtiff; .vti is VTK XML ImageData with raw appended data ("VTK File Formats", Kitware).
#include "packfoam/core/VoxelImage.hpp"

#include "packfoam/core/AtomicFile.hpp"
#include "packfoam/core/Error.hpp"
#include "packfoam/core/Log.hpp"

#include <tiffio.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <memory>
#include <sstream>

namespace packfoam {

std::size_t voxelTypeBytes(VoxelType type)
{
    switch (type) {
    case VoxelType::UInt8:
    case VoxelType::Int8: return 1;
    case VoxelType::UInt16:
    case VoxelType::Int16: return 2;
    case VoxelType::UInt32:
    case VoxelType::Int32:
    case VoxelType::Float32: return 4;
    case VoxelType::Float64: return 8;
    }
    return 1;
}

VoxelImageFormat voxelImageFormat(const std::filesystem::path& file)
{
    std::string ext = file.extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (ext == ".vti") return VoxelImageFormat::Vti;
    if (ext == ".mhd" || ext == ".mha") return VoxelImageFormat::MetaImage;
    if (ext == ".tif" || ext == ".tiff") return VoxelImageFormat::Tiff;
    return VoxelImageFormat::Raw;
}

namespace {

std::string listText(const std::vector<double>& values)
{
    std::string out = "(";
    for (std::size_t i = 0; i < values.size(); ++i) out += (i ? " " : "") + formatNumber(values[i]);
    return out + ")";
}

} // namespace

std::optional<std::uint8_t> VoxelLabels::classify(double value) const
{
    if (std::isnan(value)) return std::nullopt;
    if (solidAbove) return value > *solidAbove ? 1 : 0;
    if (solidBelow) return value < *solidBelow ? 1 : 0;
    for (double s : solidValues)
        if (value == s) return 1;
    for (double f : fluidValues)
        if (value == f) return 0;
    return std::nullopt;
}

std::string VoxelLabels::describe() const
{
    if (solidAbove) return "solidAbove " + formatNumber(*solidAbove);
    if (solidBelow) return "solidBelow " + formatNumber(*solidBelow);
    return "fluidValues " + listText(fluidValues) + " and solidValues " + listText(solidValues);
}

namespace {

/// A list of numbers, `(a b)` or one number alone.
std::vector<double> readValueList(const Dictionary& d, std::string_view key)
{
    const auto& v = d.values(key);
    std::vector<double> out;
    if (v.size() == 1 && v[0].isNumber()) out = {v[0].number};
    else out = d.getScalarList(key);
    if (out.empty()) d.fail(key, "is empty; give the image values of this phase, e.g. (0) or (1 255).");
    for (double x : out)
        if (!std::isfinite(x)) d.fail(key, "holds " + formatNumber(x) + "; give finite image values.");
    return out;
}

void warnIgnored(const Dictionary& d, std::string_view key, const std::string& why)
{
    if (d.found(key)) warning(d.where(key) + ": " + std::string(key) + " is ignored: " + why);
}

} // namespace

VoxelImageOptions readVoxelImageOptions(const Dictionary& d, const std::filesystem::path& image)
{
    VoxelImageOptions o;
    const VoxelImageFormat format = voxelImageFormat(image);
    const std::string quoted = "\"" + image.string() + "\"";
    if (format == VoxelImageFormat::Raw) {
        // dims: list of 3 integers from 1 to 4096; a raw image's voxels along x, y, z (x fastest);
        // required for raw, ignored for the other formats (their header says it).
        if (!d.found("dims"))
            d.fail("image", quoted + " is read as raw bytes (its extension is not .mhd, .mha, .tif, .tiff or .vti) and "
                            "needs dims (nx ny nz) and voxelSize [m]; add them, or give a .mhd, .tif or .vti file.");
        const auto dims = d.getScalarList("dims", 3);
        for (int a = 0; a < 3; ++a) {
            if (dims[a] < 1 || dims[a] != std::floor(dims[a]) || dims[a] > 4096)
                d.fail("dims", "(" + formatNumber(dims[0]) + " " + formatNumber(dims[1]) + " " + formatNumber(dims[2]) +
                                   ") is not allowed; give three whole numbers from 1 to 4096.");
            o.raw.cells[a] = static_cast<int>(dims[a]);
        }
        // dataType: uint8 | int8 | uint16 | int16 | uint32 | int32 | float32 | float64; the type of
        // one voxel of a raw image; default uint8.
        o.raw.type = readEnum(d, "dataType", voxelTypeNames, VoxelType::UInt8);
        // byteOrder: little | big; the byte order of a raw image's multi-byte values; default little.
        o.raw.byteOrder = readEnum(d, "byteOrder", byteOrderNames, ByteOrder::Little);
        // headerBytes: integer >= 0; bytes skipped at the start of a raw file; default 0.
        o.raw.headerBytes = static_cast<std::size_t>(d.getIntOr("headerBytes", 0, Range::closed(0, 1e15)));
    } else {
        const std::string why = "the image's own header sets it.";
        for (std::string_view key : {"dims", "dataType", "byteOrder", "headerBytes"}) warnIgnored(d, key, why);
    }
    // voxelSize: > 0 [m]; the edge of one cubic voxel; required for raw and TIFF images, and for
    // .mhd and .vti replaces the spacing of the header (MetaImage's ElementSpacing is read in
    // metres; set voxelSize when the header is in millimetres, as ITK writes it).
    if (format == VoxelImageFormat::Raw || format == VoxelImageFormat::Tiff) {
        if (!d.found("voxelSize"))
            d.fail("image", quoted + " needs voxelSize [m], the edge of one voxel: " +
                                (format == VoxelImageFormat::Tiff ? "a TIFF stack has no reliable spacing along z."
                                                                  : "raw bytes have no header."));
        o.voxelSize = d.getScalar("voxelSize", Range::positive());
    } else if (d.found("voxelSize")) {
        o.voxelSize = d.getScalar("voxelSize", Range::positive());
    }
    // solidValues, fluidValues: a number or a list of numbers; the image values that are solid
    // and those that are fluid; a voxel of any other value is refused. Defaults (1 255) and (0):
    // 0/1 and 0/255 images with 0 the pores. An inverted image: solidValues (0); fluidValues (1);
    // solidAbove T | solidBelow T: a grey image thresholded instead: values above (below) T are
    // solid, all others fluid. One of them, and not with solidValues/fluidValues.
    const bool lists = d.found("solidValues") || d.found("fluidValues");
    if (d.found("solidAbove") && d.found("solidBelow"))
        d.fail("solidBelow", "and solidAbove are both given; keep one threshold: solidAbove T if the grains are the "
                             "bright values, solidBelow T if they are the dark ones.");
    for (std::string_view key : {"solidAbove", "solidBelow"}) {
        if (!d.found(key)) continue;
        if (lists)
            d.fail(key, "and " + std::string(d.found("solidValues") ? "solidValues" : "fluidValues") +
                            " are both given; keep the threshold (a grey image) or the lists of values (a labelled one).");
        const double t = d.getScalar(key);
        if (!std::isfinite(t)) d.fail(key, formatNumber(t) + " is not allowed; give a finite threshold.");
        (key == "solidAbove" ? o.labels.solidAbove : o.labels.solidBelow) = t;
    }
    if (d.found("solidValues")) o.labels.solidValues = readValueList(d, "solidValues");
    if (d.found("fluidValues")) o.labels.fluidValues = readValueList(d, "fluidValues");
    for (double s : o.labels.solidValues)
        if (std::find(o.labels.fluidValues.begin(), o.labels.fluidValues.end(), s) != o.labels.fluidValues.end())
            d.fail(d.found("solidValues") ? "solidValues" : "fluidValues",
                   "value " + formatNumber(s) + " is both solid and fluid (" + o.labels.describe() +
                       "); give each image value one phase, e.g. solidValues (0); fluidValues (1); for an inverted image.");
    return o;
}

namespace {

/// An image's values before labelling: `count` values of `type` at `bytes[offset]`.
struct ImageValues {
    std::array<int, 3> cells{0, 0, 0};
    std::optional<double> spacing; ///< from the file, when it says one
    VoxelType type = VoxelType::UInt8;
    ByteOrder byteOrder = ByteOrder::Little;
    std::string bytes;
    std::size_t offset = 0;
    /// Where the values lie when they were not loaded (bytes empty): a data file of its own, of
    /// `fileBytes` bytes, the values from `offset` on.
    std::filesystem::path dataFile;
    std::size_t fileBytes = 0;
};

constexpr ByteOrder nativeOrder = std::endian::native == std::endian::little ? ByteOrder::Little : ByteOrder::Big;

template <class T>
T load(const char* p, bool swap)
{
    std::array<char, sizeof(T)> b;
    std::memcpy(b.data(), p, sizeof(T));
    if (swap) std::reverse(b.begin(), b.end());
    T v;
    std::memcpy(&v, b.data(), sizeof(T));
    return v;
}

/// Calls f(value as double) for every value, in file order; stops when f returns false.
template <class F>
void forEachValue(const ImageValues& im, std::size_t count, F&& f)
{
    const bool swap = im.byteOrder != nativeOrder;
    const char* p = im.bytes.data() + im.offset;
    const auto run = [&]<class T>(T) {
        for (std::size_t c = 0; c < count; ++c)
            if (!f(c, static_cast<double>(load<T>(p + c * sizeof(T), swap)))) return;
    };
    switch (im.type) {
    case VoxelType::UInt8: run(std::uint8_t{}); break;
    case VoxelType::Int8: run(std::int8_t{}); break;
    case VoxelType::UInt16: run(std::uint16_t{}); break;
    case VoxelType::Int16: run(std::int16_t{}); break;
    case VoxelType::UInt32: run(std::uint32_t{}); break;
    case VoxelType::Int32: run(std::int32_t{}); break;
    case VoxelType::Float32: run(float{}); break;
    case VoxelType::Float64: run(double{}); break;
    }
}

/// A grid of the given cells and spacing; InputError naming `file` when either is not positive.
VoxelGrid emptyGrid(const std::filesystem::path& file, std::array<int, 3> cells, double spacing)
{
    double total = 1;
    for (int a = 0; a < 3; ++a) {
        if (cells[a] < 1)
            throw InputError(file.string() + ": voxel image dimension " + std::to_string(cells[a]) +
                             " is not allowed; every dimension must be at least 1.");
        total *= cells[a];
    }
    if (total > 2147483647.0)
        throw InputError(file.string() + ": voxel image of " + formatNumber(total, 4) + " cells is larger than 2^31.");
    if (!(spacing > 0) || !std::isfinite(spacing))
        throw InputError(file.string() + ": voxel size " + formatNumber(spacing) + " is not allowed; it must be > 0 [m].");
    VoxelGrid grid;
    grid.cells = cells;
    grid.spacing = spacing;
    return grid;
}

std::string dimsText(std::array<int, 3> c)
{
    return std::to_string(c[0]) + " x " + std::to_string(c[1]) + " x " + std::to_string(c[2]);
}

/// The values of `im` labelled solid or fluid; a value that is neither is refused with the
/// values the image holds and the keys that say which are which.
VoxelGrid labelValues(const std::filesystem::path& file, const ImageValues& im, double spacing, const VoxelLabels& labels)
{
    VoxelGrid grid = emptyGrid(file, im.cells, spacing);
    const std::size_t count = grid.cellCount();
    grid.solid.resize(count);
    bool matched = true;
    forEachValue(im, count, [&](std::size_t c, double v) {
        const auto phase = labels.classify(v);
        if (!phase) return matched = false;
        grid.solid[c] = *phase;
        return true;
    });
    if (matched) return grid;
    // The refusal: how many voxels of each value (the first 4096 distinct values counted).
    std::map<double, std::size_t> census;
    std::size_t nan = 0;
    bool more = false;
    forEachValue(im, count, [&](std::size_t, double v) {
        if (std::isnan(v)) ++nan;
        else if (census.size() < 4096 || census.count(v)) ++census[v];
        else more = true;
        return true;
    });
    std::string unmatched, seen;
    int shownUnmatched = 0, shownSeen = 0;
    std::size_t unmatchedValues = 0;
    for (const auto& [v, n] : census) {
        const std::string item = formatNumber(v) + " (" + std::to_string(n) + " voxels)";
        if (!labels.classify(v)) {
            ++unmatchedValues;
            if (shownUnmatched++ < 6) unmatched += (unmatched.empty() ? "" : ", ") + item;
        }
        if (shownSeen++ < 10) seen += (seen.empty() ? "" : ", ") + item;
    }
    if (nan) unmatched += (unmatched.empty() ? "" : ", ") + std::string("NaN (") + std::to_string(nan) + " voxels)";
    if (census.size() > 10 || more) seen += ", ... (" + std::string(more ? "over 4096" : std::to_string(census.size())) + " distinct values)";
    const std::size_t neither = unmatchedValues + (nan ? 1 : 0);
    throw InputError(file.string() + ": " + std::to_string(neither) + (neither == 1 ? " value is" : " values are") +
                     " neither fluid nor solid under " + labels.describe() + ": " + unmatched +
                     "; values seen: " + seen +
                     ". Say which values are solid and which fluid in the dictionary: solidValues (...) and fluidValues (...) "
                     "for a labelled image (inverted 0/1: solidValues (0); fluidValues (1);), or solidAbove T (solidBelow T) "
                     "for a grey image.");
}

/// `count` values of `type` start at `offset`; the file must hold exactly those bytes.
void checkSize(const std::filesystem::path& file, const ImageValues& im, const std::string& layout, const std::string& fix)
{
    (void)emptyGrid(file, im.cells, 1); // each dimension >= 1, at most 2^31 cells
    const double cells = double(im.cells[0]) * im.cells[1] * im.cells[2];
    const std::size_t bytes = voxelTypeBytes(im.type);
    const std::size_t size = im.dataFile.empty() ? im.bytes.size() : im.fileBytes;
    const std::size_t have = size >= im.offset ? size - im.offset : 0;
    if (static_cast<double>(have) != cells * static_cast<double>(bytes))
        throw InputError(file.string() + ": holds " + std::to_string(have) + " bytes of voxel data" +
                         (im.offset ? " after " + std::to_string(im.offset) + " header bytes" : std::string()) + ", but " +
                         layout + " of " + dimsText(im.cells) + " " + std::string(voxelTypeNames.name(im.type)) +
                         " voxels need " + formatNumber(cells * static_cast<double>(bytes), 15) + " (" +
                         std::to_string(bytes) + " per voxel); " + fix);
}

// --- VTK XML ImageData ---------------------------------------------------------------------------

/// The value of attribute `name` in the first tag that starts with `tag` and contains `must`.
std::string attribute(const std::string& xml, const std::string& tag, const std::string& name, const std::string& must = "")
{
    std::size_t at = 0;
    while ((at = xml.find(tag, at)) != std::string::npos) {
        const std::size_t end = xml.find('>', at);
        const std::string t = xml.substr(at, end - at);
        at = end;
        if (!must.empty() && t.find(must) == std::string::npos) continue;
        const std::size_t a = t.find(" " + name + "=\"");
        if (a == std::string::npos) return "";
        const std::size_t v = a + name.size() + 3;
        return t.substr(v, t.find('"', v) - v);
    }
    return "";
}

constexpr EnumNames<VoxelType, 8> vtkTypeNames{{{{VoxelType::UInt8, "UInt8"},
                                                 {VoxelType::Int8, "Int8"},
                                                 {VoxelType::UInt16, "UInt16"},
                                                 {VoxelType::Int16, "Int16"},
                                                 {VoxelType::UInt32, "UInt32"},
                                                 {VoxelType::Int32, "Int32"},
                                                 {VoxelType::Float32, "Float32"},
                                                 {VoxelType::Float64, "Float64"}}}};

ImageValues readVtiValues(const std::filesystem::path& file, const std::string& arrayName)
{
    ImageValues im;
    im.bytes = readTextFile(file);
    const std::string& data = im.bytes;
    const std::size_t appended = data.find("<AppendedData");
    const std::string where = file.string() + ": ";
    if (data.find("<ImageData") == std::string::npos || appended == std::string::npos)
        throw InputError(where + "not a VTK XML ImageData file with appended data; write it with packSpheres "
                                 "(voxels N;) or give a .mhd, .tif or raw image.");
    const std::string xml = data.substr(0, appended + 200);
    if (xml.find("compressor=") != std::string::npos || attribute(xml, "<AppendedData", "encoding") != "raw")
        throw InputError(where + "compressed or base64 appended data is not supported; save it uncompressed, raw.");
    std::istringstream extent(attribute(xml, "<ImageData", "WholeExtent"));
    std::istringstream spacing(attribute(xml, "<ImageData", "Spacing"));
    std::array<int, 6> e{};
    std::array<double, 3> h{};
    for (int& v : e) extent >> v;
    for (double& v : h) spacing >> v;
    if (!extent || !spacing) throw InputError(where + "ImageData has no readable WholeExtent and Spacing.");
    if (std::abs(h[1] - h[0]) > 1e-9 * h[0] || std::abs(h[2] - h[0]) > 1e-9 * h[0])
        throw InputError(where + "voxels of " + formatNumber(h[0]) + " x " + formatNumber(h[1]) + " x " +
                         formatNumber(h[2]) + " m are not cubic; the lattice needs cubic cells.");
    im.cells = {e[1] - e[0], e[3] - e[2], e[5] - e[4]};
    im.spacing = h[0];
    (void)emptyGrid(file, im.cells, h[0]);
    const std::string tag = "Name=\"" + arrayName + "\"";
    const std::string type = attribute(xml, "<DataArray", "type", tag);
    if (type.empty())
        throw InputError(where + "no cell array named '" + arrayName + "'; the lattice reads the cell array '" +
                         arrayName + "' (as packSpheres writes it: UInt8, 0 fluid, 1 solid).");
    const auto voxelType = vtkTypeNames.find(type);
    if (!voxelType)
        throw InputError(where + "cell array '" + arrayName + "' is " + type + "; allowed: " + vtkTypeNames.list() + ".");
    im.type = *voxelType;
    im.byteOrder = attribute(xml, "<VTKFile", "byte_order") == "BigEndian" ? ByteOrder::Big : ByteOrder::Little;
    const std::string offsetText = attribute(xml, "<DataArray", "offset", tag);
    std::size_t offset = 0;
    const auto [end, ec] = std::from_chars(offsetText.data(), offsetText.data() + offsetText.size(), offset);
    if (offsetText.empty() || ec != std::errc() || end != offsetText.data() + offsetText.size())
        throw InputError(where + "cell array '" + arrayName + "' has no readable offset (found '" + offsetText +
                         "'); save the image with raw appended data (format=\"appended\" offset=\"N\").");
    const bool wide = attribute(xml, "<VTKFile", "header_type") != "UInt32";
    const std::size_t headerBytes = wide ? 8 : 4;
    const std::size_t underscore = data.find('_', appended);
    // Sizes compared by subtraction: a huge offset or count must not wrap around.
    if (underscore == std::string::npos || offset > data.size() - underscore - 1 ||
        headerBytes > data.size() - underscore - 1 - offset)
        throw InputError(where + "the appended data is cut short.");
    const std::size_t start = underscore + 1 + offset;
    std::uint64_t count = 0;
    if (wide) count = load<std::uint64_t>(data.data() + start, im.byteOrder != nativeOrder);
    else count = load<std::uint32_t>(data.data() + start, im.byteOrder != nativeOrder);
    const std::uint64_t need = static_cast<std::uint64_t>(im.cells[0]) * static_cast<std::uint64_t>(im.cells[1]) *
                               static_cast<std::uint64_t>(im.cells[2]) * voxelTypeBytes(im.type);
    if (count != need || count > data.size() - start - headerBytes)
        throw InputError(where + "cell array '" + arrayName + "' holds " + std::to_string(count) + " bytes; " +
                         dimsText(im.cells) + " cells of " + type + " need " + std::to_string(need) + ".");
    im.offset = start + headerBytes;
    im.bytes.resize(im.offset + need); // the rest of the file (closing tags) is not voxel data
    return im;
}

// --- MetaImage -----------------------------------------------------------------------------------

constexpr EnumNames<VoxelType, 8> metaTypeNames{{{{VoxelType::UInt8, "MET_UCHAR"},
                                                  {VoxelType::Int8, "MET_CHAR"},
                                                  {VoxelType::UInt16, "MET_USHORT"},
                                                  {VoxelType::Int16, "MET_SHORT"},
                                                  {VoxelType::UInt32, "MET_UINT"},
                                                  {VoxelType::Int32, "MET_INT"},
                                                  {VoxelType::Float32, "MET_FLOAT"},
                                                  {VoxelType::Float64, "MET_DOUBLE"}}}};

std::vector<double> numbers(const std::string& text)
{
    std::istringstream in(text);
    std::vector<double> out;
    double v = 0;
    while (in >> v) out.push_back(v);
    if (!in.eof()) out.push_back(std::nan(""));
    return out;
}

bool metaBool(const std::string& where, const std::string& key, const std::string& value)
{
    std::string v = value;
    std::transform(v.begin(), v.end(), v.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (v == "true" || v == "1") return true;
    if (v == "false" || v == "0") return false;
    throw InputError(where + ": " + key + " = " + value + " is not allowed; use True or False.");
}

/// The header of a MetaImage and its values; with `load` false the values of a separate data file
/// are not read, only located (ImageValues::dataFile).
ImageValues readMetaImageValues(const std::filesystem::path& file, bool load = true)
{
    ImageValues im;
    std::string text = readTextFile(file);
    const std::string name = file.string();
    std::map<std::string, std::pair<std::string, int>> keys; // value, line
    std::size_t pos = 0;
    int line = 0;
    std::string dataFile;
    while (pos < text.size()) {
        ++line;
        std::size_t eol = text.find('\n', pos);
        const std::size_t next = eol == std::string::npos ? text.size() : eol + 1;
        std::string row = text.substr(pos, (eol == std::string::npos ? text.size() : eol) - pos);
        pos = next;
        if (!row.empty() && row.back() == '\r') row.pop_back();
        if (row.find_first_not_of(" \t") == std::string::npos) continue;
        const std::size_t eq = row.find('=');
        const auto trim = [](std::string s) {
            const auto a = s.find_first_not_of(" \t");
            const auto b = s.find_last_not_of(" \t");
            return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
        };
        if (eq == std::string::npos)
            throw InputError(name + ":" + std::to_string(line) + ": '" + row.substr(0, 80) +
                             "' is not a MetaImage header line (Key = Value); is this the .mhd header, not its data?");
        const std::string key = trim(row.substr(0, eq));
        const std::string value = trim(row.substr(eq + 1));
        keys[key] = {value, line};
        if (key == "ElementDataFile") {
            dataFile = value;
            break; // the last key: a LOCAL image's data follow this line
        }
    }
    const auto where = [&](const std::string& key) { return name + ":" + std::to_string(keys.at(key).second); };
    const auto need = [&](const std::string& key) -> const std::string& {
        const auto it = keys.find(key);
        if (it == keys.end())
            throw InputError(name + ": the MetaImage header has no " + key + " (it needs NDims, DimSize, ElementType "
                                    "and, last, ElementDataFile); is it a .mhd header?");
        return it->second.first;
    };
    need("ElementDataFile");
    if (keys.count("ObjectType") && keys["ObjectType"].first != "Image")
        throw InputError(where("ObjectType") + ": ObjectType = " + keys["ObjectType"].first +
                         " is not an image; only ObjectType = Image is read.");
    const auto ndims = numbers(need("NDims"));
    if (ndims.size() != 1 || (ndims[0] != 2 && ndims[0] != 3))
        throw InputError(where("NDims") + ": NDims = " + need("NDims") + " is not allowed; a 3-D image (or one 2-D slice) has NDims = 3 (2).");
    const std::size_t n = static_cast<std::size_t>(ndims[0]);
    const auto dims = numbers(need("DimSize"));
    if (dims.size() != n)
        throw InputError(where("DimSize") + ": DimSize = " + need("DimSize") + " does not give NDims = " +
                         std::to_string(n) + " sizes.");
    im.cells = {1, 1, 1};
    for (std::size_t a = 0; a < n; ++a) {
        if (!(dims[a] >= 1 && dims[a] <= 4096 && dims[a] == std::floor(dims[a])))
            throw InputError(where("DimSize") + ": DimSize = " + need("DimSize") +
                             " is not allowed; each size is a whole number from 1 to 4096.");
        im.cells[a] = static_cast<int>(dims[a]);
    }
    const std::string spacingKey = keys.count("ElementSpacing") ? "ElementSpacing" : keys.count("ElementSize") ? "ElementSize" : "";
    if (!spacingKey.empty()) {
        const auto h = numbers(keys[spacingKey].first);
        if (h.size() != n || !std::all_of(h.begin(), h.end(), [](double x) { return x > 0 && std::isfinite(x); }))
            throw InputError(where(spacingKey) + ": " + spacingKey + " = " + keys[spacingKey].first + " is not " +
                             std::to_string(n) + " positive numbers.");
        for (std::size_t a = 1; a < n; ++a)
            if (std::abs(h[a] - h[0]) > 1e-6 * h[0])
                throw InputError(where(spacingKey) + ": " + spacingKey + " = " + keys[spacingKey].first +
                                 ": the voxels are not cubic; the lattice needs cubic cells (resample the image).");
        im.spacing = h[0];
    }
    const std::string& type = need("ElementType");
    const auto voxelType = metaTypeNames.find(type);
    if (!voxelType)
        throw InputError(where("ElementType") + ": ElementType = " + type + " is not read; allowed: " +
                         metaTypeNames.list() + " (save the segmented image as one of them, e.g. MET_UCHAR).");
    im.type = *voxelType;
    if (keys.count("ElementNumberOfChannels") && numbers(keys["ElementNumberOfChannels"].first) != std::vector<double>{1})
        throw InputError(where("ElementNumberOfChannels") + ": ElementNumberOfChannels = " +
                         keys["ElementNumberOfChannels"].first + "; a segmented image has 1 channel.");
    if (keys.count("BinaryData") && !metaBool(where("BinaryData"), "BinaryData", keys["BinaryData"].first))
        throw InputError(where("BinaryData") + ": BinaryData = False (ASCII values) is not read; save the image binary.");
    if (keys.count("CompressedData") && metaBool(where("CompressedData"), "CompressedData", keys["CompressedData"].first))
        throw InputError(where("CompressedData") + ": CompressedData = True (.zraw) is not read; save the image "
                                                   "uncompressed (.raw), e.g. without 'compress' in ITK's or Fiji's writer.");
    for (const char* key : {"BinaryDataByteOrderMSB", "ElementByteOrderMSB"})
        if (keys.count(key)) im.byteOrder = metaBool(where(key), key, keys[key].first) ? ByteOrder::Big : ByteOrder::Little;
    long long headerSize = 0;
    if (keys.count("HeaderSize")) {
        const auto hs = numbers(keys["HeaderSize"].first);
        if (hs.size() != 1 || hs[0] < -1 || hs[0] != std::floor(hs[0]) || hs[0] > 1e15)
            throw InputError(where("HeaderSize") + ": HeaderSize = " + keys["HeaderSize"].first +
                             " is not allowed; give the bytes before the data, or -1 for data at the end of the file.");
        headerSize = static_cast<long long>(hs[0]);
    }
    const std::string fix = "check DimSize and ElementType in " + name + ", or HeaderSize if the data file has a header of its own";
    if (dataFile == "LOCAL") {
        im.bytes = std::move(text);
        im.offset = pos;
    } else {
        if (dataFile.rfind("LIST", 0) == 0 || dataFile.find('%') != std::string::npos || dataFile.empty())
            throw InputError(where("ElementDataFile") + ": ElementDataFile = " + dataFile +
                             " (one file per slice) is not read; save the image as one data file (or a TIFF stack).");
        const std::filesystem::path data = file.parent_path() / dataFile;
        if (!std::filesystem::exists(data))
            throw IoError(where("ElementDataFile") + ": ElementDataFile = " + dataFile + ": " + data.string() +
                          " does not exist; put the data file beside the header or fix ElementDataFile.");
        if (load) {
            im.bytes = readTextFile(data);
        } else {
            im.dataFile = data;
            im.fileBytes = static_cast<std::size_t>(std::filesystem::file_size(data));
        }
    }
    const std::size_t needBytes = static_cast<std::size_t>(im.cells[0]) * static_cast<std::size_t>(im.cells[1]) *
                                  static_cast<std::size_t>(im.cells[2]) * voxelTypeBytes(im.type);
    const std::size_t size = im.dataFile.empty() ? im.bytes.size() : im.fileBytes;
    if (headerSize == -1) im.offset = size >= needBytes ? size - needBytes : 0;
    else im.offset += static_cast<std::size_t>(headerSize);
    checkSize(dataFile == "LOCAL" ? file : file.parent_path() / dataFile, im, "the header's DimSize and ElementType", fix + ".");
    return im;
}

// --- TIFF ----------------------------------------------------------------------------------------

/// libtiff's error and warning handlers for one file: errors kept for the message, warnings
/// (unknown private tags of microscope software) dropped.
int keepTiffError(TIFF*, void* user, const char* module, const char* fmt, va_list ap)
{
    char buffer[512];
    std::vsnprintf(buffer, sizeof buffer, fmt, ap);
    auto& message = *static_cast<std::string*>(user);
    if (message.empty()) message = std::string(module ? module : "libtiff") + ": " + buffer;
    return 1;
}
int dropTiffWarning(TIFF*, void*, const char*, const char*, va_list) { return 1; }

struct TiffCloser {
    void operator()(TIFF* t) const { TIFFClose(t); }
};
using TiffFile = std::unique_ptr<TIFF, TiffCloser>;

TiffFile openTiff(const std::filesystem::path& file, const char* mode, std::string& message)
{
    TIFFOpenOptions* options = TIFFOpenOptionsAlloc();
    TIFFOpenOptionsSetErrorHandlerExtR(options, keepTiffError, &message);
    TIFFOpenOptionsSetWarningHandlerExtR(options, dropTiffWarning, nullptr);
    TiffFile tiff(TIFFOpenExt(file.c_str(), mode, options));
    TIFFOpenOptionsFree(options);
    return tiff;
}

ImageValues readTiffValues(const std::filesystem::path& file)
{
    const std::string name = file.string();
    if (!std::filesystem::exists(file)) throw IoError(name + ": cannot read the TIFF stack: no such file.");
    std::string message;
    const TiffFile tiff = openTiff(file, "r", message);
    if (!tiff) throw InputError(name + ": not a readable TIFF file (" + message + ").");
    ImageValues im;
    im.byteOrder = nativeOrder; // libtiff hands the samples in the host's order
    std::uint32_t width = 0, height = 0;
    std::uint16_t bits = 0, format = 0;
    int page = 0;
    do {
        std::uint32_t w = 0, h = 0;
        std::uint16_t b = 1, spp = 1, f = SAMPLEFORMAT_UINT;
        TIFFGetField(tiff.get(), TIFFTAG_IMAGEWIDTH, &w);
        TIFFGetField(tiff.get(), TIFFTAG_IMAGELENGTH, &h);
        TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_BITSPERSAMPLE, &b);
        TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_SAMPLESPERPIXEL, &spp);
        TIFFGetFieldDefaulted(tiff.get(), TIFFTAG_SAMPLEFORMAT, &f);
        const std::string at = name + ": page " + std::to_string(page + 1);
        if (spp != 1)
            throw InputError(at + " has " + std::to_string(spp) + " samples per pixel; a segmented image is one grey or "
                                  "label channel (save it as 8- or 16-bit greyscale).");
        if (page == 0) {
            width = w;
            height = h;
            bits = b;
            format = f;
            const std::optional<VoxelType> type =
                f == SAMPLEFORMAT_UINT ? (b == 8 ? VoxelType::UInt8 : b == 16 ? VoxelType::UInt16 : b == 32 ? VoxelType::UInt32 : std::optional<VoxelType>{})
                : f == SAMPLEFORMAT_INT ? (b == 8 ? VoxelType::Int8 : b == 16 ? VoxelType::Int16 : b == 32 ? VoxelType::Int32 : std::optional<VoxelType>{})
                : f == SAMPLEFORMAT_IEEEFP ? (b == 32 ? VoxelType::Float32 : b == 64 ? VoxelType::Float64 : std::optional<VoxelType>{})
                                          : std::optional<VoxelType>{};
            if (!type)
                throw InputError(at + " has " + std::to_string(b) + "-bit samples of format " + std::to_string(f) +
                                 "; read are 8-, 16- and 32-bit integers and 32- and 64-bit floats (save the stack as "
                                 "8- or 16-bit greyscale).");
            im.type = *type;
            if (w < 1 || h < 1 || w > 4096 || h > 4096)
                throw InputError(at + " is " + std::to_string(w) + " x " + std::to_string(h) +
                                 " pixels; each side must be from 1 to 4096.");
        } else if (w != width || h != height || b != bits || f != format) {
            throw InputError(at + " is " + std::to_string(w) + " x " + std::to_string(h) + ", " + std::to_string(b) +
                             "-bit, but page 1 is " + std::to_string(width) + " x " + std::to_string(height) + ", " +
                             std::to_string(bits) + "-bit; every page of a stack must be alike.");
        }
        if (page >= 4096 || double(width) * height * (page + 1) > 2147483647.0)
            throw InputError(name + ": more than " + std::to_string(page) + " pages of " + std::to_string(width) + " x " +
                             std::to_string(height) + "; the stack is larger than the lattice allows (4096 pages, 2^31 voxels).");
        const std::size_t bytes = voxelTypeBytes(im.type);
        const std::size_t row = std::size_t{width} * bytes;
        const std::size_t start = im.bytes.size();
        im.bytes.resize(start + row * height);
        char* out = im.bytes.data() + start;
        if (TIFFIsTiled(tiff.get())) {
            std::uint32_t tw = 0, th = 0;
            TIFFGetField(tiff.get(), TIFFTAG_TILEWIDTH, &tw);
            TIFFGetField(tiff.get(), TIFFTAG_TILELENGTH, &th);
            if (tw == 0 || th == 0 || std::size_t{tw} * th > std::size_t{4096} * 4096)
                throw InputError(at + ": tiles of " + std::to_string(tw) + " x " + std::to_string(th) +
                                 " pixels are not read (at most 4096 x 4096); save the stack in strips or smaller tiles.");
            std::vector<char> tile(static_cast<std::size_t>(TIFFTileSize(tiff.get())));
            for (std::uint32_t y0 = 0; y0 < height; y0 += th)
                for (std::uint32_t x0 = 0; x0 < width; x0 += tw) {
                    if (tile.size() < std::size_t{tw} * th * bytes ||
                        TIFFReadTile(tiff.get(), tile.data(), x0, y0, 0, 0) < 0)
                        throw InputError(at + ": tile at (" + std::to_string(x0) + ", " + std::to_string(y0) +
                                         ") cannot be decoded (" + message + ").");
                    for (std::uint32_t y = y0; y < std::min(height, y0 + th); ++y)
                        std::memcpy(out + y * row + std::size_t{x0} * bytes, tile.data() + std::size_t{y - y0} * tw * bytes,
                                    std::size_t{std::min(tw, width - x0)} * bytes);
                }
        } else {
            if (static_cast<std::size_t>(TIFFScanlineSize(tiff.get())) != row)
                throw InputError(at + ": its rows are not " + std::to_string(row) + " bytes; save the stack uncompressed "
                                      "or with a standard compression, one sample per pixel.");
            for (std::uint32_t y = 0; y < height; ++y)
                if (TIFFReadScanline(tiff.get(), out + y * row, y, 0) < 0)
                    throw InputError(at + ": row " + std::to_string(y) + " cannot be decoded (" + message + ").");
        }
        ++page;
    } while (TIFFReadDirectory(tiff.get()));
    if (!message.empty()) throw InputError(name + ": " + message);
    im.cells = {static_cast<int>(width), static_cast<int>(height), page};
    return im;
}

// --- Raw -----------------------------------------------------------------------------------------

ImageValues readRawValues(const std::filesystem::path& file, const RawLayout& layout, bool load = true)
{
    ImageValues im;
    im.cells = layout.cells;
    im.type = layout.type;
    im.byteOrder = layout.byteOrder;
    if (load) {
        im.bytes = readTextFile(file);
    } else {
        if (!std::filesystem::exists(file)) throw IoError(file.string() + ": cannot read the raw image: no such file.");
        im.dataFile = file;
        im.fileBytes = static_cast<std::size_t>(std::filesystem::file_size(file));
    }
    im.offset = layout.headerBytes;
    checkSize(file, im, "dims (" + std::to_string(layout.cells[0]) + " " + std::to_string(layout.cells[1]) + " " +
                            std::to_string(layout.cells[2]) + ") and dataType",
              "fix dims, dataType or headerBytes in the dictionary, or the file.");
    return im;
}

} // namespace

namespace {

/// The voxel edge of an image: the dictionary's voxelSize, else the file's.
double imageSpacing(const std::filesystem::path& file, const VoxelImageOptions& options, const ImageValues& im)
{
    if (!options.voxelSize && !im.spacing)
        throw InputError(file.string() + ": the image says no voxel size; give voxelSize [m] in the dictionary.");
    const double spacing = options.voxelSize ? *options.voxelSize : *im.spacing;
    if (!options.voxelSize && spacing > 1e-3)
        warning(file.string() + ": voxels of " + formatNumber(spacing) + " read as metres; if the header is in "
                "millimetres (ITK's convention), set voxelSize to the edge in metres (" + formatNumber(spacing * 1e-3) + ").");
    return spacing;
}

/// The header and, where the values lie in a file of their own (raw, a MetaImage's data file),
/// only their place in it; otherwise the values too.
ImageValues readHeader(const std::filesystem::path& file, const VoxelImageOptions& options)
{
    switch (voxelImageFormat(file)) {
    case VoxelImageFormat::Vti: return readVtiValues(file, "solid");
    case VoxelImageFormat::MetaImage: return readMetaImageValues(file, false);
    case VoxelImageFormat::Tiff: return readTiffValues(file);
    case VoxelImageFormat::Raw: return readRawValues(file, options.raw, false);
    }
    return {};
}

} // namespace

VoxelGrid readVoxelImage(const std::filesystem::path& file, const VoxelImageOptions& options)
{
    ImageValues im;
    switch (voxelImageFormat(file)) {
    case VoxelImageFormat::Vti: im = readVtiValues(file, "solid"); break;
    case VoxelImageFormat::MetaImage: im = readMetaImageValues(file); break;
    case VoxelImageFormat::Tiff: im = readTiffValues(file); break;
    case VoxelImageFormat::Raw: im = readRawValues(file, options.raw); break;
    }
    return labelValues(file, im, imageSpacing(file, options, im), options.labels);
}

VoxelImageHeader readVoxelImageHeader(const std::filesystem::path& file, const VoxelImageOptions& options)
{
    const ImageValues im = readHeader(file, options);
    return {im.cells, imageSpacing(file, options, im), !im.dataFile.empty()};
}

VoxelGrid readVoxelImageLayers(const std::filesystem::path& file, const VoxelImageOptions& options, int axis, int first,
                               int count)
{
    ImageValues im = readHeader(file, options);
    if (axis < 0 || axis > 2) throw InputError("readVoxelImageLayers: axis " + std::to_string(axis) + " is not 0, 1 or 2.");
    const int layers = im.cells[static_cast<std::size_t>(axis)];
    if (count < 1 || count > layers)
        throw InputError("readVoxelImageLayers: " + std::to_string(count) + " layers of an image of " + std::to_string(layers) + ".");
    const double spacing = imageSpacing(file, options, im);
    const std::size_t b = voxelTypeBytes(im.type);
    const auto nx = static_cast<std::size_t>(im.cells[0]), ny = static_cast<std::size_t>(im.cells[1]),
               nz = static_cast<std::size_t>(im.cells[2]);
    const auto layerOf = [&](int l) { return static_cast<std::size_t>(((first + l) % layers + layers) % layers); };
    ImageValues part = im;
    part.cells[static_cast<std::size_t>(axis)] = count;
    part.offset = 0;
    part.dataFile.clear();
    std::string& out = part.bytes;
    out.clear();
    out.reserve(static_cast<std::size_t>(part.cells[0]) * static_cast<std::size_t>(part.cells[1]) *
                static_cast<std::size_t>(part.cells[2]) * b);
    // Rows of nx values, read from the data file at their place (or cut from the values loaded).
    std::ifstream in;
    if (!im.dataFile.empty()) {
        in.open(im.dataFile, std::ios::binary);
        if (!in) throw IoError(im.dataFile.string() + ": cannot read the image's data.");
    }
    std::string row(nx * b, '\0');
    const auto readRow = [&](std::size_t j, std::size_t k) -> const std::string& {
        const std::size_t at = im.offset + (k * ny + j) * nx * b;
        if (im.dataFile.empty()) {
            row.assign(im.bytes, at, nx * b);
        } else {
            in.seekg(static_cast<std::streamoff>(at));
            in.read(row.data(), static_cast<std::streamsize>(row.size()));
            if (!in) throw IoError(im.dataFile.string() + ": the image's data end before row " + std::to_string(k * ny + j) + ".");
        }
        return row;
    };
    for (std::size_t k = 0; k < static_cast<std::size_t>(part.cells[2]); ++k)
        for (std::size_t j = 0; j < static_cast<std::size_t>(part.cells[1]); ++j) {
            const std::size_t wk = axis == 2 ? layerOf(static_cast<int>(k)) : k, wj = axis == 1 ? layerOf(static_cast<int>(j)) : j;
            const std::string& r = readRow(wj, wk);
            if (axis != 0) {
                out += r;
                continue;
            }
            for (int i = 0; i < count; ++i) out.append(r, layerOf(i) * b, b);
        }
    (void)nz;
    return labelValues(file, part, spacing, options.labels);
}

void writeMetaImage(const std::filesystem::path& mhd, const VoxelGrid& grid)
{
    std::filesystem::path raw = mhd;
    raw.replace_extension(".raw");
    writeFileAtomically(raw, [&](std::ostream& out) {
        out.write(reinterpret_cast<const char*>(grid.solid.data()), static_cast<std::streamsize>(grid.solid.size()));
    });
    const auto shortest = [](double x) { // the shortest text that reads back as x
        std::array<char, 32> b{};
        return std::string(b.data(), std::to_chars(b.data(), b.data() + b.size(), x).ptr);
    };
    const std::string h = shortest(grid.spacing);
    const std::string c = shortest(grid.spacing / 2);
    std::ostringstream header;
    // Offset is the centre of the first voxel, so the cells cover the box from the origin.
    header << "ObjectType = Image\nNDims = 3\nBinaryData = True\nBinaryDataByteOrderMSB = False\n"
           << "CompressedData = False\nTransformMatrix = 1 0 0 0 1 0 0 0 1\nOffset = " << c << ' ' << c << ' ' << c
           << "\nCenterOfRotation = 0 0 0\nElementSpacing = " << h << ' ' << h << ' ' << h << "\nDimSize = "
           << grid.cells[0] << ' ' << grid.cells[1] << ' ' << grid.cells[2]
           << "\nElementType = MET_UCHAR\nElementDataFile = " << raw.filename().string() << '\n';
    writeTextFile(mhd, header.str());
}

void writeTiffStack(const std::filesystem::path& file, const VoxelGrid& grid)
{
    if (!file.parent_path().empty()) std::filesystem::create_directories(file.parent_path());
    std::filesystem::path temporary = file;
    temporary += ".tmp";
    std::string message;
    {
        const TiffFile tiff = openTiff(temporary, "w", message);
        if (!tiff) throw IoError(file.string() + ": cannot write the TIFF stack (" + message + ").");
        const auto [nx, ny, nz] = grid.cells;
        const float perCm = static_cast<float>(0.01 / grid.spacing);
        for (int k = 0; k < nz && message.empty(); ++k) {
            TIFF* t = tiff.get();
            TIFFSetField(t, TIFFTAG_IMAGEWIDTH, static_cast<std::uint32_t>(nx));
            TIFFSetField(t, TIFFTAG_IMAGELENGTH, static_cast<std::uint32_t>(ny));
            TIFFSetField(t, TIFFTAG_BITSPERSAMPLE, 8);
            TIFFSetField(t, TIFFTAG_SAMPLESPERPIXEL, 1);
            TIFFSetField(t, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
            TIFFSetField(t, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
            TIFFSetField(t, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
            TIFFSetField(t, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
            TIFFSetField(t, TIFFTAG_ROWSPERSTRIP, static_cast<std::uint32_t>(ny));
            TIFFSetField(t, TIFFTAG_RESOLUTIONUNIT, RESUNIT_CENTIMETER);
            TIFFSetField(t, TIFFTAG_XRESOLUTION, perCm);
            TIFFSetField(t, TIFFTAG_YRESOLUTION, perCm);
            TIFFSetField(t, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
            TIFFSetField(t, TIFFTAG_PAGENUMBER, static_cast<std::uint16_t>(k), static_cast<std::uint16_t>(nz));
            std::vector<std::uint8_t> row(static_cast<std::size_t>(nx));
            for (int j = 0; j < ny && message.empty(); ++j) {
                std::memcpy(row.data(), grid.solid.data() + grid.index(0, j, k), row.size());
                if (TIFFWriteScanline(t, row.data(), static_cast<std::uint32_t>(j), 0) < 0 && message.empty())
                    message = "row " + std::to_string(j) + " of page " + std::to_string(k + 1) + " not written";
            }
            if (message.empty() && !TIFFWriteDirectory(t) && message.empty()) message = "page " + std::to_string(k + 1) + " not written";
        }
    }
    std::error_code ec;
    if (message.empty()) std::filesystem::rename(temporary, file, ec);
    if (!message.empty() || ec) {
        std::filesystem::remove(temporary, ec);
        throw IoError(file.string() + ": cannot write the TIFF stack (" + (message.empty() ? ec.message() : message) + ").");
    }
}

} // namespace packfoam
