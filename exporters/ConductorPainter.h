#pragma once

#include "ictus/Types.h"

#include <cstdint>
#include <string>
#include <vector>

namespace ictus
{

/** An image in Cairo's and JUCE's ARGB32 layout: premultiplied, one native-endian 32-bit word per pixel
    (bytes B, G, R, A on little-endian machines), rows of stride bytes. */
struct PixelImage
{
    int width = 0;
    int height = 0;
    int stride = 0;                 ///< bytes per row (width * 4)
    std::vector<std::uint8_t> data; ///< height * stride bytes

    /** An image of the given size, filled with opaque white. */
    PixelImage (int w, int h);
    PixelImage() = default;

    /** The pixel at (x, y) as 0xAARRGGBB. */
    std::uint32_t pixel (int x, int y) const;
};

/** Writes an image as PNG (atomically); throws ictus::Error naming the file when it cannot. */
void writePng (const PixelImage& image, const std::string& path);

/** Reads a PNG into ARGB32; throws ictus::Error naming the file when it cannot. */
PixelImage readPng (const std::string& path);

/** The colours of the reference renderers (§8). */
enum class ConductorPalette
{
    diffusionConductor, ///< DC: blue (0, 128, 255), red (255, 41, 51)
    virtualConductor    ///< VC: blue (78, 164, 216), red (159, 41, 54)
};

/** What the painter draws besides the figure. */
struct PainterOverlay
{
    double beatFlash = 0.0; ///< 0 to 1: the strength of a flash at a music beat (a coloured frame around the picture)
    std::string elapsed;    ///< text at the bottom left, e.g. "0:12.3" (empty: none)
    std::string title;      ///< text at the top left (empty: none)
};

/** How the painter draws the figure. */
struct PainterStyle
{
    ConductorPalette palette = ConductorPalette::diffusionConductor;
    int trailFrames = 30; ///< wrist trail length in frames (§8: 30); 0 for none
    bool wristMarkers = true;
    bool whiteBackground = true; ///< false: leave the image's pixels under the figure
};

/**
 * Draws the conductor as the paper's figures do (§8): limbs as filled blue ellipses, wrist trails over the last 30
 * frames fading from red (newest) to white (oldest), wrist markers; anti-aliased, with Cairo, into an ARGB32 buffer.
 * The unit square of ConductorMotion100 coordinates is fitted, centred, into the image; line sizes are the reference
 * renderer's at 600 pixels, scaled. The same code draws the video frames and the plugin editor. Torch- and JUCE-free.
 */
class ConductorPainter
{
public:
    /** A painter with the given style. */
    explicit ConductorPainter (PainterStyle style = {});

    /** Draws frame `frame` of the motion (fractional frames interpolate linearly) into the pixels. */
    void paint (std::uint8_t* pixels, int width, int height, int stride, const Motion& motion, double frame,
                const PainterOverlay& overlay = {}) const;

    /** Draws into a PixelImage. */
    void paint (PixelImage& image, const Motion& motion, double frame, const PainterOverlay& overlay = {}) const;

    /** The style in use. */
    const PainterStyle& style() const { return paintStyle; }

private:
    PainterStyle paintStyle;
};

/** The elapsed-time text the video overlay shows, "m:ss.d". */
std::string formatElapsed (double seconds);

} // namespace ictus
