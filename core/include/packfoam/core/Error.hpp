// Typed exceptions of packFoam. Libraries throw these; only an app's main catches
// and prints them (see AppArgs.hpp: runApp), so every message reaches the user once.
#pragma once

#include <stdexcept>
#include <string>

namespace packfoam {

/// Base of every packFoam error; what() is the full message shown to the user.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

/// Bad input: a dictionary, a file or an option. The message names the file:line,
/// the key, the value seen, what is allowed and the fix.
class InputError : public Error {
public:
    using Error::Error;
};

/// A file could not be read or written.
class IoError : public Error {
public:
    using Error::Error;
};

/// Numerical trouble (NaN, divergence, a failed check on a result). Never written out as a result.
class NumericalError : public Error {
public:
    using Error::Error;
};

/// An external program (OpenFOAM, gnuplot) failed or is missing.
class ExternalError : public Error {
public:
    using Error::Error;
};

} // namespace packfoam
