// A VTK XML file with appended raw data read back independently of core's writer: its XML part,
// each DataArray's attributes and values, for the tests of the writer and of the files the apps
// write (Kitware, "VTK File Formats", XML formats, header_type UInt64, little-endian host).
#pragma once

#include <algorithm>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace packfoam::test {

inline std::string readBytes(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

/// The attributes of an XML start tag, e.g. `type="Float64" Name="radius"`.
inline std::map<std::string, std::string> attributes(const std::string& tag)
{
    std::map<std::string, std::string> a;
    static const std::regex attr(R"re(([A-Za-z_]+)="([^"]*)")re");
    for (auto it = std::sregex_iterator(tag.begin(), tag.end(), attr); it != std::sregex_iterator(); ++it)
        a[(*it)[1]] = (*it)[2];
    return a;
}

/// The attributes of every start tag named `name` in `xml`, in order.
inline std::vector<std::map<std::string, std::string>> tags(const std::string& xml, const std::string& name)
{
    std::vector<std::map<std::string, std::string>> out;
    const std::string open = "<" + name + " ";
    for (auto p = xml.find(open); p != std::string::npos; p = xml.find(open, p + 1))
        out.push_back(attributes(xml.substr(p, xml.find('>', p) - p)));
    return out;
}

/// A VTK XML file read back independently of the writer: the XML part, every DataArray's
/// attributes, and the raw bytes of each array taken from the appended block.
struct VtkFile {
    std::string xml;
    std::map<std::string, std::string> root;
    std::vector<std::map<std::string, std::string>> arrays;
    std::map<std::string, std::string> payload; // array name -> its bytes

    explicit VtkFile(const std::filesystem::path& file)
    {
        const std::string bytes = readBytes(file);
        const std::string marker = "<AppendedData encoding=\"raw\">";
        const auto m = bytes.find(marker);
        if (m == std::string::npos) throw std::runtime_error("no raw AppendedData");
        xml = bytes.substr(0, m);
        const auto underscore = bytes.find('_', m + marker.size());
        if (underscore == std::string::npos) throw std::runtime_error("no '_' before the data");
        for (auto i = m + marker.size(); i < underscore; ++i)
            if (!std::isspace(static_cast<unsigned char>(bytes[i])))
                throw std::runtime_error("junk before '_'");
        const std::size_t base = underscore + 1;

        const auto v = xml.find("<VTKFile");
        root = attributes(xml.substr(v, xml.find('>', v) - v));
        std::size_t end = base; // end of the last block
        for (auto p = xml.find("<DataArray"); p != std::string::npos; p = xml.find("<DataArray", p + 1)) {
            auto a = attributes(xml.substr(p, xml.find('>', p) - p));
            const std::size_t at = base + std::stoull(a.at("offset"));
            std::uint64_t count = 0;
            if (at + 8 > bytes.size()) throw std::runtime_error("offset past the end");
            std::memcpy(&count, bytes.data() + at, 8); // little endian host assumed by the test
            if (at + 8 + count > bytes.size()) throw std::runtime_error("block past the end");
            payload[a.at("Name")] = bytes.substr(at + 8, count);
            end = std::max<std::size_t>(end, at + 8 + count);
            arrays.push_back(std::move(a));
        }
        const std::string tail = "\n  </AppendedData>\n</VTKFile>\n";
        if (bytes.substr(end) != tail) throw std::runtime_error("bytes after the last block");
    }

    const std::map<std::string, std::string>& array(const std::string& name) const
    {
        for (const auto& a : arrays)
            if (a.at("Name") == name) return a;
        throw std::runtime_error("no array " + name);
    }

    template <class T>
    std::vector<T> values(const std::string& name) const
    {
        const std::string& b = payload.at(name);
        std::vector<T> v(b.size() / sizeof(T));
        std::memcpy(v.data(), b.data(), v.size() * sizeof(T));
        return v;
    }
};

} // namespace packfoam::test
