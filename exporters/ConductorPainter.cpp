#include "ConductorPainter.h"

#include "core/AtomicFile.h"
#include "ictus/Error.h"
#include "data/Skeleton.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>

namespace ictus
{

namespace
{
struct Rgb
{
    double r, g, b;
};

struct Palette
{
    Rgb blue, red;
};

constexpr Rgb white { 1.0, 1.0, 1.0 };
constexpr Rgb grey { 120 / 255.0, 120 / 255.0, 120 / 255.0 };
constexpr Rgb flash { 1.0, 0.62, 0.0 };

Palette paletteFor (ConductorPalette palette)
{
    if (palette == ConductorPalette::virtualConductor)
        return { { 78 / 255.0, 164 / 255.0, 216 / 255.0 }, { 159 / 255.0, 41 / 255.0, 54 / 255.0 } };
    return { { 0.0, 128 / 255.0, 1.0 }, { 1.0, 41 / 255.0, 51 / 255.0 } };
}

/** Maps ConductorMotion100's unit square into the image, centred; `unit` is one reference pixel (600 px frame). */
struct View
{
    double scale, offsetX, offsetY, unit;

    View (int width, int height)
        : scale (std::min (width, height)), offsetX ((width - scale) / 2), offsetY ((height - scale) / 2),
          unit (scale / 600.0)
    {
    }

    double px (double x) const { return offsetX + x * scale; }
    double py (double y) const { return offsetY + y * scale; }
};

struct Point
{
    double x, y;
};

/** A joint at a fractional frame, interpolated linearly and mapped to pixels. */
Point jointAt (const Motion& motion, double frame, int joint, const View& view)
{
    const double clamped = std::clamp (frame, 0.0, double (motion.frames - 1));
    const int f0 = int (std::floor (clamped));
    const int f1 = std::min (f0 + 1, motion.frames - 1);
    const double t = clamped - f0;
    const double x = motion.x (f0, joint) * (1 - t) + motion.x (f1, joint) * t;
    const double y = motion.y (f0, joint) * (1 - t) + motion.y (f1, joint) * t;
    return { view.px (x), view.py (y) };
}

void setColour (cairo_t* cr, Rgb c, double alpha = 1.0)
{
    cairo_set_source_rgba (cr, c.r, c.g, c.b, alpha);
}

void strokeCircle (cairo_t* cr, Point c, double radius, double width)
{
    cairo_new_path (cr);
    cairo_arc (cr, c.x, c.y, radius, 0, 2 * M_PI);
    cairo_set_line_width (cr, width);
    cairo_stroke (cr);
}

void fillCircle (cairo_t* cr, Point c, double radius)
{
    cairo_new_path (cr);
    cairo_arc (cr, c.x, c.y, radius, 0, 2 * M_PI);
    cairo_fill (cr);
}

/** A limb: a filled ellipse centred at the midpoint, half-axes (length / 2, 3 reference pixels), along the limb. */
void fillLimb (cairo_t* cr, Point a, Point b, const View& view)
{
    const double dx = b.x - a.x, dy = b.y - a.y;
    const double halfLength = std::max (0.5 * std::hypot (dx, dy), 0.25);
    cairo_save (cr);
    cairo_translate (cr, 0.5 * (a.x + b.x), 0.5 * (a.y + b.y));
    cairo_rotate (cr, std::atan2 (dy, dx));
    cairo_scale (cr, halfLength, 3.0 * view.unit);
    cairo_new_path (cr);
    cairo_arc (cr, 0, 0, 1, 0, 2 * M_PI);
    cairo_restore (cr);
    cairo_fill (cr);
}

/** The wrist trace (§8.4): frames f-30 .. f-1, oldest whitest, circles of radius 2 and width 2. */
void drawTrails (cairo_t* cr, const Motion& motion, double frame, int trailFrames, const Palette& p, const View& v)
{
    const int current = int (std::floor (frame));
    for (int i = 0; i < trailFrames; ++i)
    {
        const int f = current - trailFrames + i;
        if (f < 0)
            continue;
        const double a = double (i) / trailFrames;
        setColour (cr, { a * p.red.r + (1 - a), a * p.red.g + (1 - a), a * p.red.b + (1 - a) });
        for (int wrist : skeleton::wrists)
            strokeCircle (cr, jointAt (motion, f, wrist, v), 2 * v.unit, 2 * v.unit);
    }
}

/** The wrist markers (§8.6): white disc, red centre ring of radius 2, red ring of radius 10. */
void drawWristMarkers (cairo_t* cr, const Motion& motion, double frame, const Palette& p, const View& v)
{
    for (int wrist : skeleton::wrists)
    {
        const Point c = jointAt (motion, frame, wrist, v);
        setColour (cr, white);
        fillCircle (cr, c, 13.5 * v.unit);
        setColour (cr, p.red);
        strokeCircle (cr, c, 2 * v.unit, 2 * v.unit);
        strokeCircle (cr, c, 10 * v.unit, 2 * v.unit);
    }
}

void drawText (cairo_t* cr, const std::string& text, double x, double y, double size)
{
    cairo_select_font_face (cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size (cr, size);
    setColour (cr, grey);
    cairo_move_to (cr, x, y);
    cairo_show_text (cr, text.c_str());
}

void drawOverlay (cairo_t* cr, const PainterOverlay& overlay, int width, int height)
{
    const double unit = std::min (width, height) / 600.0;
    if (overlay.beatFlash > 0.0)
    {
        const double w = 12 * unit;
        setColour (cr, flash, std::min (overlay.beatFlash, 1.0));
        cairo_set_line_width (cr, w);
        cairo_rectangle (cr, w / 2, w / 2, width - w, height - w);
        cairo_stroke (cr);
    }
    if (! overlay.title.empty())
        drawText (cr, overlay.title, 24 * unit, 40 * unit, 22 * unit);
    if (! overlay.elapsed.empty())
        drawText (cr, overlay.elapsed, 24 * unit, height - 24 * unit, 20 * unit);
}

using SurfacePtr = std::unique_ptr<cairo_surface_t, decltype (&cairo_surface_destroy)>;
using ContextPtr = std::unique_ptr<cairo_t, decltype (&cairo_destroy)>;
} // namespace

PixelImage::PixelImage (int w, int h) : width (w), height (h), stride (w * 4), data (std::size_t (h) * w * 4, 0xff)
{
    check (w > 0 && h > 0, "PixelImage: size must be positive, got " + std::to_string (w) + "x" + std::to_string (h));
}

std::uint32_t PixelImage::pixel (int x, int y) const
{
    std::uint32_t value;
    std::memcpy (&value, data.data() + std::size_t (y) * stride + std::size_t (x) * 4, 4);
    return value;
}

ConductorPainter::ConductorPainter (PainterStyle style) : paintStyle (style) {}

void ConductorPainter::paint (std::uint8_t* pixels, int width, int height, int stride, const Motion& motion,
                              double frame, const PainterOverlay& overlay) const
{
    check (width > 0 && height > 0 && stride >= width * 4, "ConductorPainter: bad image size");
    if (paintStyle.whiteBackground)
        for (int y = 0; y < height; ++y)
            std::memset (pixels + std::size_t (y) * stride, 0xff, std::size_t (width) * 4);
    SurfacePtr surface (cairo_image_surface_create_for_data (pixels, CAIRO_FORMAT_ARGB32, width, height, stride),
                        &cairo_surface_destroy);
    ContextPtr cr (cairo_create (surface.get()), &cairo_destroy);
    if (motion.frames > 0)
    {
        const View view (width, height);
        const Palette palette = paletteFor (paintStyle.palette);
        drawTrails (cr.get(), motion, frame, paintStyle.trailFrames, palette, view);
        setColour (cr.get(), palette.blue);
        for (const auto& [a, b] : skeleton::drawnLimbs)
            fillLimb (cr.get(), jointAt (motion, frame, a, view), jointAt (motion, frame, b, view), view);
        if (paintStyle.wristMarkers)
            drawWristMarkers (cr.get(), motion, frame, palette, view);
    }
    drawOverlay (cr.get(), overlay, width, height);
    cairo_surface_flush (surface.get());
}

void ConductorPainter::paint (PixelImage& image, const Motion& motion, double frame,
                              const PainterOverlay& overlay) const
{
    paint (image.data.data(), image.width, image.height, image.stride, motion, frame, overlay);
}

std::string formatElapsed (double seconds)
{
    const int tenths = int (std::floor (std::max (seconds, 0.0) * 10 + 1e-6));
    char text[32];
    std::snprintf (text, sizeof (text), "%d:%02d.%d", tenths / 600, (tenths / 10) % 60, tenths % 10);
    return text;
}

void writePng (const PixelImage& image, const std::string& path)
{
    writeFileAtomically (
        path,
        [&] (const std::string& temp)
        {
            SurfacePtr surface (cairo_image_surface_create_for_data (const_cast<std::uint8_t*> (image.data.data()),
                                                                     CAIRO_FORMAT_ARGB32, image.width, image.height,
                                                                     image.stride),
                                &cairo_surface_destroy);
            const cairo_status_t status = cairo_surface_write_to_png (surface.get(), temp.c_str());
            if (status != CAIRO_STATUS_SUCCESS)
                throw Error (path, std::string ("cannot write PNG: ") + cairo_status_to_string (status));
        });
}

PixelImage readPng (const std::string& path)
{
    SurfacePtr surface (cairo_image_surface_create_from_png (path.c_str()), &cairo_surface_destroy);
    if (cairo_surface_status (surface.get()) != CAIRO_STATUS_SUCCESS)
        throw Error (path,
                     std::string ("cannot read PNG: ") + cairo_status_to_string (cairo_surface_status (surface.get())));
    PixelImage image (cairo_image_surface_get_width (surface.get()), cairo_image_surface_get_height (surface.get()));
    cairo_surface_flush (surface.get());
    const int sourceStride = cairo_image_surface_get_stride (surface.get());
    const unsigned char* source = cairo_image_surface_get_data (surface.get());
    for (int y = 0; y < image.height; ++y)
        std::memcpy (image.data.data() + std::size_t (y) * image.stride, source + std::size_t (y) * sourceStride,
                     std::size_t (image.width) * 4);
    return image;
}

} // namespace ictus
