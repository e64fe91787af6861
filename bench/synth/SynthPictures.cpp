// Cairo pictures of generated motion for docs/synth.
#include "SynthPictures.h"

#include "data/Skeleton.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>

namespace ictus::synth
{

namespace
{

void drawPose (cairo_t* cr, const Motion& m, int frame, double ox, double size)
{
    for (int back = 30; back >= 1; --back)
    {
        const int f = frame - back;
        if (f < 0)
            continue;
        const double a = 1.0 - back / 30.0;
        cairo_set_source_rgb (cr, 1.0, 1.0 - 0.84 * a, 1.0 - 0.8 * a);
        for (int w : skeleton::wrists)
        {
            cairo_arc (cr, ox + m.x (f, w) * size, m.y (f, w) * size, 2.5, 0, 2 * M_PI);
            cairo_fill (cr);
        }
    }
    cairo_set_source_rgb (cr, 0.0, 0.5, 1.0);
    cairo_set_line_width (cr, 6);
    cairo_set_line_cap (cr, CAIRO_LINE_CAP_ROUND);
    for (const auto& [a, b] : skeleton::drawnLimbs)
    {
        cairo_move_to (cr, ox + m.x (frame, a) * size, m.y (frame, a) * size);
        cairo_line_to (cr, ox + m.x (frame, b) * size, m.y (frame, b) * size);
        cairo_stroke (cr);
    }
    for (int w : skeleton::wrists)
    {
        cairo_set_source_rgb (cr, 1.0, 0.16, 0.2);
        cairo_set_line_width (cr, 2);
        cairo_arc (cr, ox + m.x (frame, w) * size, m.y (frame, w) * size, 10, 0, 2 * M_PI);
        cairo_stroke (cr);
    }
}

void label (cairo_t* cr, double x, double y, const std::string& text, double sizePt = 14)
{
    cairo_set_source_rgb (cr, 0.1, 0.1, 0.1);
    cairo_set_font_size (cr, sizePt);
    cairo_move_to (cr, x, y);
    cairo_show_text (cr, text.c_str());
}

void save (cairo_surface_t* surface, const std::string& path)
{
    cairo_surface_write_to_png (surface, path.c_str());
    cairo_surface_destroy (surface);
}

} // namespace

void drawFrames (const Motion& m, const std::vector<int>& frames, const std::string& pngPath)
{
    const double size = 400;
    cairo_surface_t* surface =
        cairo_image_surface_create (CAIRO_FORMAT_RGB24, int (size * double (frames.size())), int (size));
    cairo_t* cr = cairo_create (surface);
    cairo_set_source_rgb (cr, 1, 1, 1);
    cairo_paint (cr);
    for (std::size_t i = 0; i < frames.size(); ++i)
    {
        drawPose (cr, m, frames[i], double (i) * size, size);
        char text[64];
        std::snprintf (text, sizeof text, "t = %.2f s", frames[i] / 30.0);
        label (cr, double (i) * size + 10, 24, text);
        cairo_set_source_rgb (cr, 0.8, 0.8, 0.8);
        cairo_rectangle (cr, double (i) * size, 0, size, size);
        cairo_stroke (cr);
    }
    cairo_destroy (cr);
    save (surface, pngPath);
}

void drawTrajectory (const Motion& m, const std::vector<double>& trueBeats, const std::vector<double>& motionBeats,
                     double from, double to, const std::string& title, const std::string& pngPath)
{
    const double W = 1400, H = 560, pathSize = 500;
    cairo_surface_t* surface = cairo_image_surface_create (CAIRO_FORMAT_RGB24, int (W), int (H));
    cairo_t* cr = cairo_create (surface);
    cairo_set_source_rgb (cr, 1, 1, 1);
    cairo_paint (cr);
    const int f0 = int (from * 30), f1 = std::min (m.frames, int (to * 30));
    // left: 2D wrist paths (the image region x 0.15..0.85, y 0.2..0.9)
    auto px = [&] (double x) { return 30 + (x - 0.15) / 0.7 * pathSize; };
    auto py = [&] (double y) { return 40 + (y - 0.2) / 0.7 * pathSize; };
    for (int w : skeleton::wrists)
    {
        if (w == skeleton::rightWrist)
            cairo_set_source_rgb (cr, 0.85, 0.1, 0.1);
        else
            cairo_set_source_rgb (cr, 0.1, 0.3, 0.9);
        cairo_set_line_width (cr, 1.5);
        for (int f = f0; f < f1; ++f)
            (f == f0 ? cairo_move_to : cairo_line_to) (cr, px (m.x (f, w)), py (m.y (f, w)));
        cairo_stroke (cr);
    }
    cairo_set_source_rgb (cr, 0.3, 0.3, 0.3);
    for (int j : { 5, 6, 11, 12, 0 })
    {
        cairo_arc (cr, px (m.x (f0, j)), py (m.y (f0, j)), 4, 0, 2 * M_PI);
        cairo_fill (cr);
    }
    label (cr, 30, 24, "wrist paths (red: right hand, blue: left), grey: shoulders, hips, nose");
    // right: speed envelope with beats
    const std::vector<double> speed = motionSpeed (m.xy.data(), m.frames, layout::joints);
    double top = 1e-9;
    for (int f = f0; f < f1; ++f)
        top = std::max (top, speed[std::size_t (f)]);
    const double x0 = 600, x1 = W - 20, y0 = 60, y1 = H - 60;
    auto tx = [&] (double t) { return x0 + (t - from) / (to - from) * (x1 - x0); };
    cairo_set_line_width (cr, 1);
    cairo_set_source_rgb (cr, 0.6, 0.6, 0.6);
    for (double t : trueBeats)
        if (t >= from && t < to)
        {
            cairo_move_to (cr, tx (t), y0);
            cairo_line_to (cr, tx (t), y1);
            cairo_stroke (cr);
        }
    cairo_set_source_rgb (cr, 0.0, 0.0, 0.0);
    cairo_set_line_width (cr, 1.5);
    for (int f = f0; f < f1; ++f)
        (f == f0 ? cairo_move_to : cairo_line_to) (cr, tx (f / 30.0), y1 - speed[std::size_t (f)] / top * (y1 - y0));
    cairo_stroke (cr);
    cairo_set_source_rgb (cr, 0.85, 0.1, 0.1);
    for (double t : motionBeats)
        if (t >= from && t < to)
        {
            cairo_arc (cr, tx (t), y1 - speed[std::size_t (std::lround (t * 30))] / top * (y1 - y0), 4, 0, 2 * M_PI);
            cairo_fill (cr);
        }
    label (cr, x0, 24, title);
    label (cr, x0, 44,
           "summed joint speed (black), true beats (grey lines), motion beats = speed minima, order 10 (red)", 12);
    char text[64];
    std::snprintf (text, sizeof text, "%.0f s", from);
    label (cr, x0, y1 + 20, text, 12);
    std::snprintf (text, sizeof text, "%.0f s", to);
    label (cr, x1 - 30, y1 + 20, text, 12);
    cairo_destroy (cr);
    save (surface, pngPath);
}

void drawMel (const MelFrames& mel, const std::vector<double>& trueBeats, double from, double to,
              const std::string& pngPath)
{
    const int f0 = int (from * layout::melFps), f1 = std::min (mel.frames, int (to * layout::melFps)), w = f1 - f0,
              h = layout::melBins * 2;
    cairo_surface_t* surface = cairo_image_surface_create (CAIRO_FORMAT_RGB24, w, h + 20);
    unsigned char* data = cairo_image_surface_get_data (surface);
    const int stride = cairo_image_surface_get_stride (surface);
    cairo_surface_flush (surface);
    for (int y = 0; y < h + 20; ++y)
        for (int x = 0; x < w; ++x)
        {
            const float v = y < h ? mel.at (f0 + x, y / 2) : 1.0f;
            auto* px = reinterpret_cast<uint32_t*> (data + y * stride) + x;
            const auto c = uint32_t (std::clamp (v, 0.0f, 1.0f) * 255.0f);
            *px = y < h ? (c << 16) | (uint32_t (std::pow (v, 2.0f) * 200) << 8) | (255 - c) : 0xFFFFFFu;
        }
    cairo_surface_mark_dirty (surface);
    cairo_t* cr = cairo_create (surface);
    cairo_set_source_rgb (cr, 1, 1, 1);
    cairo_set_line_width (cr, 1);
    for (double t : trueBeats)
        if (t >= from && t < to)
        {
            cairo_move_to (cr, (t - from) * layout::melFps + 0.5, h);
            cairo_line_to (cr, (t - from) * layout::melFps + 0.5, h + 20);
            cairo_set_source_rgb (cr, 0.1, 0.1, 0.1);
            cairo_stroke (cr);
        }
    cairo_destroy (cr);
    save (surface, pngPath);
}

} // namespace ictus::synth
