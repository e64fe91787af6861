#include "models/M2SGan.h"

#include "ictus/Error.h"

#include <gtest/gtest.h>

#include <thread>

using namespace ictus;

namespace
{
M2SGanGenerator smallGenerator()
{
    torch::manual_seed (13);
    M2SGanGenerator g;
    g->eval();
    return g;
}

/** Frames that are exactly zero in every coordinate (what the reference leaves in an ungenerated tail). */
int64_t zeroFrames (const torch::Tensor& motion)
{
    return (motion.abs().sum ({ 1, 2 }) == 0).sum().item<int64_t>();
}
} // namespace

TEST (M2SGan, GeneratorShapesAndRange)
{
    auto g = smallGenerator();
    torch::NoGradGuard noGrad;
    const auto out = g->forward (torch::rand ({ 2, 90 * 4, 128 }), torch::randn ({ 2, 4, 8 }));
    EXPECT_EQ (out.sizes(), (std::vector<int64_t> { 2, 120, 13, 2 }));
    EXPECT_TRUE ((out >= 0).all().item<bool>() && (out <= 1).all().item<bool>());
    EXPECT_THROW (g->forward (torch::rand ({ 1, 90 * 4 + 1, 128 }), torch::randn ({ 1, 4, 8 })), Error);
    EXPECT_THROW (g->forward (torch::rand ({ 1, 90 * 2, 128 }), torch::randn ({ 1, 2, 8 })), Error);
}

TEST (M2SGan, FaithfulPieceLeavesTheShortTailAtZeroAndFixedPieceFillsIt)
{
    auto g = smallGenerator();
    const int64_t melFrames = 90 * 63 + 50; // 63.56 s: one full chunk, then a 3.56 s tail (< 5 s)
    const auto mel = torch::rand ({ melFrames, 128 });
    const auto faithful = generatePiece (g, mel, { true, 1 });
    EXPECT_EQ (faithful.size (0), melFrames / 3 + 1);
    EXPECT_EQ (zeroFrames (faithful.slice (0, 0, 1800)), 0);
    EXPECT_EQ (zeroFrames (faithful.slice (0, 1800)), faithful.size (0) - 1800);
    const auto fixed = generatePiece (g, mel, { false, 1 });
    EXPECT_EQ (fixed.size (0), (melFrames + 2) / 3);
    EXPECT_EQ (zeroFrames (fixed), 0);
    // Full chunks are generated identically in both modes (same seed, same first noise draw).
    EXPECT_TRUE (torch::allclose (fixed.slice (0, 0, 1800), faithful.slice (0, 0, 1800)));
}

TEST (M2SGan, FaithfulPieceGeneratesALongTailCutToWholeSeconds)
{
    auto g = smallGenerator();
    const int64_t melFrames = 90 * 6 + 40; // 6.44 s: one partial chunk of 6 s, then 0.44 s of zeros
    const auto faithful = generatePiece (g, torch::rand ({ melFrames, 128 }), { true, 2 });
    EXPECT_EQ (faithful.size (0), melFrames / 3 + 1);
    EXPECT_EQ (zeroFrames (faithful.slice (0, 0, 180)), 0);
    EXPECT_EQ (zeroFrames (faithful.slice (0, 180)), faithful.size (0) - 180);
    const auto shortPiece = generatePiece (g, torch::rand ({ 100, 128 }), { false, 3 }); // 1.1 s, padded to 5 s
    EXPECT_EQ (shortPiece.size (0), 34);
    EXPECT_EQ (zeroFrames (shortPiece), 0);
}

TEST (M2SGan, UsableFromABackgroundThreadWhileAnotherRuns)
{
    auto g = smallGenerator();
    const auto mel = torch::rand ({ 90 * 5, 128 });
    const auto expected = generatePiece (g, mel, { false, 4 });
    torch::Tensor fromThread;
    std::thread worker ([&] { fromThread = generatePiece (g, mel, { false, 4 }); });
    const auto here = generatePiece (g, mel, { false, 4 });
    worker.join();
    EXPECT_TRUE (torch::allclose (fromThread, expected));
    EXPECT_TRUE (torch::allclose (here, expected));
}
