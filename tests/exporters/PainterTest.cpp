#include "ConductorPainter.h"
#include "ExporterTestSupport.h"
#include "TestMotion.h"
#include "ictus/Error.h"
#include "data/Skeleton.h"

#include <cmath>
#include <cstdlib>

using namespace ictus;

namespace
{
struct Rgb
{
    int r, g, b;
};

Rgb rgbAt (const PixelImage& image, double x, double y)
{
    const std::uint32_t p = image.pixel (int (std::floor (x)), int (std::floor (y)));
    return { int ((p >> 16) & 255), int ((p >> 8) & 255), int (p & 255) };
}

bool near (Rgb a, Rgb b, int tolerance)
{
    return std::abs (a.r - b.r) <= tolerance && std::abs (a.g - b.g) <= tolerance && std::abs (a.b - b.b) <= tolerance;
}

std::string describe (Rgb c)
{
    return "(" + std::to_string (c.r) + ", " + std::to_string (c.g) + ", " + std::to_string (c.b) + ")";
}

constexpr Rgb white { 255, 255, 255 }, blue { 0, 128, 255 }, red { 255, 41, 51 };
} // namespace

TEST (Painter, RendersAKnownPoseLikeTheCommittedReferenceImage)
{
    const Motion motion = test::conductingMotion (60);
    PixelImage image (320, 240);
    ConductorPainter painter;
    PainterOverlay overlay;
    overlay.title = "Ictus";
    painter.paint (image, motion, 45.0, overlay);
    const std::string referencePath = test::repoPath ("tests/exporters/data/painter_reference.png");
    if (std::getenv ("ICTUS_UPDATE_REFERENCE") != nullptr)
        writePng (image, referencePath);
    writePng (image, test::tempDir ("painter") + "/rendered.png");
    const PixelImage reference = readPng (referencePath);
    ASSERT_EQ (reference.width, image.width);
    ASSERT_EQ (reference.height, image.height);
    long long differing = 0;
    double sum = 0;
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x)
        {
            const Rgb a = rgbAt (image, x, y), b = rgbAt (reference, x, y);
            const int worst = std::max ({ std::abs (a.r - b.r), std::abs (a.g - b.g), std::abs (a.b - b.b) });
            differing += worst > 48;
            sum += worst;
        }
    const double pixels = double (image.width) * image.height;
    std::printf ("painter vs reference: %.4f%% of pixels differ by > 48, mean worst-channel difference %.3f\n",
                 100.0 * differing / pixels, sum / pixels);
    EXPECT_LT (differing / pixels, 0.002) << "at most 0.2% of pixels may differ (anti-aliasing, font versions)";
    EXPECT_LT (sum / pixels, 1.0);
}

TEST (Painter, DrawsThePapersColoursWhereThePoseSaysAt600Pixels)
{
    const Motion motion = test::conductingMotion (60);
    PixelImage image (600, 600);
    ConductorPainter().paint (image, motion, 50.0);
    const int f = 50;
    auto at = [&] (int j) { return std::pair<double, double> { motion.x (f, j) * 600, motion.y (f, j) * 600 }; };
    const auto [sx, sy] = at (skeleton::leftShoulder);
    const auto [hx, hy] = at (skeleton::leftHip);
    const Rgb torso = rgbAt (image, 0.5 * (sx + hx), 0.5 * (sy + hy));
    EXPECT_TRUE (near (torso, blue, 12)) << "torso side midpoint " << describe (torso);
    const auto [wx, wy] = at (skeleton::rightWrist);
    EXPECT_TRUE (near (rgbAt (image, wx + 6, wy), white, 12))
        << "white marker disc " << describe (rgbAt (image, wx + 6, wy));
    EXPECT_TRUE (near (rgbAt (image, wx + 10, wy), red, 20))
        << "red ring at radius 10 " << describe (rgbAt (image, wx + 10, wy));
    EXPECT_TRUE (near (rgbAt (image, 3, 3), white, 0)) << "white background";
    const Rgb anti = rgbAt (image, 0.5 * (sx + hx) + 3.0, 0.5 * (sy + hy));
    (void) anti;
}

TEST (Painter, BeatFlashFramesThePictureAndFadesOut)
{
    const Motion motion = test::conductingMotion (10);
    PixelImage plain (200, 200), flashed (200, 200);
    ConductorPainter painter;
    painter.paint (plain, motion, 5.0);
    PainterOverlay overlay;
    overlay.beatFlash = 1.0;
    painter.paint (flashed, motion, 5.0, overlay);
    EXPECT_TRUE (near (rgbAt (plain, 1, 100), white, 0));
    EXPECT_FALSE (near (rgbAt (flashed, 1, 100), white, 30)) << describe (rgbAt (flashed, 1, 100));
    EXPECT_TRUE (near (rgbAt (flashed, 100, 100), rgbAt (plain, 100, 100), 0)) << "the flash only frames the picture";
}

TEST (Painter, FractionalFramesInterpolateBetweenFrames)
{
    Motion motion = test::conductingMotion (2);
    PixelImage a (300, 300), b (300, 300);
    PainterStyle style;
    style.trailFrames = 0;
    ConductorPainter painter (style);
    painter.paint (a, motion, 0.5);
    Motion middle;
    middle.frames = 1;
    for (std::size_t i = 0; i < motion.xy.size() / 2; ++i)
        middle.xy.push_back (0.5f * (motion.xy[i] + motion.xy[i + motion.xy.size() / 2]));
    painter.paint (b, middle, 0.0);
    long long differing = 0;
    for (int y = 0; y < 300; ++y)
        for (int x = 0; x < 300; ++x)
            differing += ! near (rgbAt (a, x, y), rgbAt (b, x, y), 8);
    EXPECT_LT (differing, 30);
}

TEST (Painter, PngRoundTripKeepsPixelsAndBadPathsThrow)
{
    PixelImage image (17, 9);
    ConductorPainter().paint (image, test::conductingMotion (3), 2.0);
    const std::string path = test::tempDir ("png") + "/a.png";
    writePng (image, path);
    const PixelImage back = readPng (path);
    ASSERT_EQ (back.width, 17);
    for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 17; ++x)
            EXPECT_EQ (back.pixel (x, y) | 0xff000000u, image.pixel (x, y) | 0xff000000u);
    EXPECT_THROW (readPng ("/nonexistent/a.png"), Error);
    EXPECT_THROW (writePng (image, "/nonexistent/a.png"), Error);
    EXPECT_EQ (formatElapsed (75.35), "1:15.3");
}
