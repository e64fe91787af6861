// The beat network: shapes, chunked inference equal to one pass, its targets and loss, and that it learns the
// beats of a click track well enough for the decoder to find them.
#include "ictus/Error.h"
#include "beats/BeatDecoder.h"
#include "models/BeatNet.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace ictus;

namespace
{
/** (1, seconds x 90, 128): a loud mel frame on every beat (every `period` seconds) over a quiet background. */
torch::Tensor clickMel (double seconds, double period)
{
    auto mel = torch::full ({ 1, int64_t (seconds * 90), 128 }, 0.2f);
    for (double t = 0.5; t < seconds; t += period)
        mel[0][int64_t (std::lround (t * 90))] = 0.9f;
    return mel;
}

BeatNetConfig small()
{
    BeatNetConfig c;
    c.channels = 8;
    c.layers = 3;
    c.dropout = 0.0;
    return c;
}
} // namespace

TEST (BeatNet, GivesTwoLogitsPerMotionFrameAndRefusesBadShapes)
{
    BeatNet net (small());
    EXPECT_EQ (net->forward (torch::rand ({ 2, 100, 128 })).sizes(), (std::vector<int64_t> { 2, 34, 2 }));
    EXPECT_EQ (net->receptiveRadius(), 14) << "(2^3 - 1) x (5 - 1) / 2";
    EXPECT_THROW (net->forward (torch::rand ({ 2, 100, 64 })), Error);
    EXPECT_THROW (net->forward (torch::rand ({ 100, 128 })), Error);
}

TEST (BeatNet, ItsDecodersTempoPriorIsReadBackAndOneOutOfRangeIsRefused)
{
    auto c = small();
    EXPECT_EQ (BeatNetConfig::fromJson (c.toJson()).decoderPreferredBpm, BeatDecoderOptions().preferredBpm);
    auto old = c.toJson();
    old.erase ("decoder_preferred_bpm"); // a network saved before the key existed: the decoder's own default
    EXPECT_EQ (BeatNetConfig::fromJson (old).decoderPreferredBpm, BeatDecoderOptions().preferredBpm);
    c.decoderPreferredBpm = 72.5;
    EXPECT_EQ (BeatNetConfig::fromJson (c.toJson()).decoderPreferredBpm, 72.5);
    auto bad = c.toJson();
    bad["decoder_preferred_bpm"] = 10.0;
    EXPECT_THROW (BeatNetConfig::fromJson (bad), Error);
    bad["decoder_preferred_bpm"] = "fast";
    EXPECT_THROW (BeatNetConfig::fromJson (bad), Error);
}

TEST (BeatNet, ActivationsOfALongPieceInChunksEqualOnePass)
{
    torch::manual_seed (3);
    BeatNet net (small());
    net->eval();
    const int frames = (BeatNetImpl::chunkFrames * 2 + 100) * 3 + 2; // two chunks and a part, not a multiple of 3
    const auto mel = torch::rand ({ 1, frames, 128 });
    const auto a = net->activations (mel.data_ptr<float>(), frames);
    torch::NoGradGuard noGrad;
    const auto whole = torch::sigmoid (net->forward (mel)[0]).contiguous();
    ASSERT_EQ (a.beat.size(), std::size_t (whole.size (0)));
    ASSERT_EQ (a.downbeat.size(), a.beat.size());
    const auto chunked = torch::stack ({ torch::tensor (a.beat), torch::tensor (a.downbeat) }, 1);
    const double worst = (chunked - whole).abs().max().item<double>();
    EXPECT_LT (worst, 1e-5) << "chunks with receptiveRadius context see what one pass sees";
}

TEST (BeatNet, TargetsMarkTheNearestFrameAndHalfItsNeighbours)
{
    const auto t = beatTargets ({ 1.0, 2.02 }, { 1.0 }, 90);
    ASSERT_EQ (t.sizes(), (std::vector<int64_t> { 90, 2 }));
    EXPECT_EQ (t[30][0].item<float>(), 1.0f);
    EXPECT_EQ (t[29][0].item<float>(), 0.5f);
    EXPECT_EQ (t[31][0].item<float>(), 0.5f);
    EXPECT_EQ (t[61][0].item<float>(), 1.0f) << "2.02 s is nearest frame 61";
    EXPECT_EQ (t[30][1].item<float>(), 1.0f);
    EXPECT_EQ (t[61][1].item<float>(), 0.0f);
    EXPECT_EQ (t.select (1, 0).sum().item<float>(), 4.0f);
    EXPECT_THROW (beatLoss (torch::zeros ({ 1, 90, 2 }), t), Error) << "targets need the batch dimension";
}

TEST (BeatNet, LearnsTheBeatsOfAClickTrackForTheDecoder)
{
    torch::manual_seed (1);
    BeatNet net (small());
    const double period = 0.55;
    const auto mel = clickMel (20.0, period);
    std::vector<double> beats;
    for (double t = 0.5; t < 20.0; t += period)
        beats.push_back (t);
    const auto targets = beatTargets (beats, {}, 600).unsqueeze (0);
    torch::optim::Adam adam (net->parameters(), torch::optim::AdamOptions (1e-2));
    double first = 0.0, last = 0.0;
    for (int step = 0; step < 150; ++step)
    {
        adam.zero_grad();
        auto loss = beatLoss (net->forward (mel), targets);
        loss.backward();
        adam.step();
        (step == 0 ? first : last) = loss.item<double>();
    }
    EXPECT_LT (last, first / 3);
    const auto decoded = decodeBeats (net->activations (mel.data_ptr<float>(), int (mel.size (1))).beat);
    int found = 0;
    for (double b : beats)
        found += std::any_of (decoded.begin(), decoded.end(), [b] (double d) { return std::abs (d - b) < 0.05; });
    EXPECT_GE (found, int (beats.size()) - 2) << decoded.size() << " decoded";
    EXPECT_LE (decoded.size(), beats.size() + 2);
}
