// Running the picture renderer (renderPictures, render/) as a child process: Debian's VTK draws
// through X11 only and aborts without a display, so the reports never render in-process. Without
// DISPLAY the renderer runs under `xvfb-run -a`; a missing program, a failed or a stuck render
// comes back as a one-line reason, and the caller writes its report without the picture.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace packfoam {

/// The apt line given when a picture cannot be drawn for want of a display server.
inline constexpr const char* xvfbInstallHint = "install it with 'apt-get install -y xvfb xauth'";

/// How the renderer is found and run.
struct RendererOptions {
    /// A name is looked for beside the running program (build/bin), then on PATH; a name holding
    /// '/' is used as it is.
    std::string program = "renderPictures";
    double timeoutSeconds = 180; ///< the child (and its X server) is killed after this long
    int width = 1200;            ///< [pixels]
    int height = 900;            ///< [pixels]
};

/// What came of one picture: made, or why not (one line: what is missing and how to get it).
struct RenderOutcome {
    bool made = false;
    std::string reason; ///< empty when made
    explicit operator bool() const { return made; }
};

/// The renderer's full path: `program` beside /proc/self/exe, then on PATH (findExecutable).
std::optional<std::filesystem::path> findRenderer(const std::string& program);

/// Runs `<renderer> <args> --output <png> --size WxH`, under `xvfb-run -a` when DISPLAY is unset,
/// and checks that a non-empty `png` came out. Never throws for the render itself: a missing
/// renderer or xvfb-run, a non-zero exit (the last line of its output quoted), a signal, the
/// timeout or no PNG are the outcome's reason. The child's output goes to <png>.log, removed on success.
RenderOutcome runRenderer(const std::vector<std::string>& args, const std::filesystem::path& png,
                          const RendererOptions& options = {});

/// The packing picture: packing.csv's spheres coloured by radius, the box, a 3/4 view.
RenderOutcome renderPackingPicture(const std::filesystem::path& packingCsv, const std::filesystem::path& png,
                                   const RendererOptions& options = {});

/// The velocity picture: |u| / U_Darcy on the middle plane of an LBM fields .vti that holds the
/// flow axis (0 x, 1 y, 2 z), the solid grey.
RenderOutcome renderVelocityPicture(const std::filesystem::path& fieldsVti, int flowAxis,
                                    const std::filesystem::path& png, const RendererOptions& options = {});

} // namespace packfoam
