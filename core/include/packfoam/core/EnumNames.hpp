#pragma once
// One table per enum: the words a dictionary accepts, the JSON writers print and the error
// messages list come from the same place, so they cannot drift apart.
//
//   inline constexpr EnumNames<Drive, 2> driveNames{{{{Drive::Pressure, "pressure"},
//                                                     {Drive::BodyForce, "bodyForce"}}}};
//   Drive d = readEnum(dict, "drive", driveNames, Drive::BodyForce);
//   j["drive"] = driveNames.name(d);

#include "packfoam/core/Dictionary.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

namespace packfoam {

template <class E, std::size_t N>
struct EnumNames {
    std::array<std::pair<E, std::string_view>, N> entries;

    /// The word for `value`; every enumerator must be in the table.
    constexpr std::string_view name(E value) const
    {
        for (const auto& [e, word] : entries)
            if (e == value) return word;
        throw std::logic_error("EnumNames: an enumerator without a name");
    }
    /// The enumerator named `word`, or nothing.
    constexpr std::optional<E> find(std::string_view word) const
    {
        for (const auto& [e, w] : entries)
            if (w == word) return e;
        return std::nullopt;
    }
    /// The words in table order, for messages and Dictionary::getChoice.
    std::vector<std::string_view> words() const
    {
        std::vector<std::string_view> out;
        for (const auto& entry : entries) out.push_back(entry.second);
        return out;
    }
    /// "a | b | c", as the dictionary errors list the allowed words.
    std::string list() const
    {
        std::string out;
        for (const auto& entry : entries) out += (out.empty() ? "" : " | ") + std::string(entry.second);
        return out;
    }
};

/// Reads `key` as one of the table's words; `fallback` when the key is absent (required if
/// none). An unknown word is refused with file:line and the list of allowed words.
template <class E, std::size_t N>
E readEnum(const Dictionary& dict, std::string_view key, const EnumNames<E, N>& names,
           std::optional<std::type_identity_t<E>> fallback = std::nullopt)
{
    const std::optional<std::string_view> fallbackWord =
        fallback ? std::optional<std::string_view>(names.name(*fallback)) : std::nullopt;
    return *names.find(dict.getChoice(key, names.words(), fallbackWord));
}

/// The axes as dictionaries and JSON files name them (flowDirection x | y | z): 0, 1, 2.
inline constexpr EnumNames<int, 3> axisNames{{{{0, "x"}, {1, "y"}, {2, "z"}}}};

/// lbmDict's and poreMeshDict's `flowDirection`: an axis, or nullopt for `all` (the permeability
/// tensor from one run along each axis, core/PermeabilityTensor.hpp).
inline constexpr EnumNames<std::optional<int>, 4> flowDirectionNames{
    {{{0, "x"}, {1, "y"}, {2, "z"}, {std::nullopt, "all"}}}};

} // namespace packfoam
