// The C++ beat tracker against the independent numpy port (scripts/fixtures/beats_fixtures.py).
#include "beats/Beats.h"

#include "core/Npy.h"

#include "TestSupport.h"

#include <gtest/gtest.h>

#include <cmath>

namespace
{

/** A fixture file of one case. */
ictus::NpyArray fixture (const std::string& name, const std::string& part)
{
    return ictus::readNpy (ictus::test::repoPath ("tests/beats/fixtures/beats_" + name + "_" + part + ".npy"));
}

} // namespace

class BeatsFixture : public ::testing::TestWithParam<const char*>
{
};

TEST_P (BeatsFixture, MatchesTheNumpyPort)
{
    const std::string name = GetParam();
    const auto melFile = fixture (name, "mel");
    ASSERT_EQ (melFile.shape().size(), 2u);
    const auto mel = melFile.toFloats();
    const auto env = ictus::onsetStrength (mel.data(), int (melFile.shape()[0]), int (melFile.shape()[1]));

    // Onset envelope: float64 sums of 8 float32 bins in a different order: 1e-12.
    const auto expectedEnv = fixture (name, "env").toDoubles();
    ASSERT_EQ (env.size(), expectedEnv.size());
    for (std::size_t t = 0; t < env.size(); ++t)
        ASSERT_NEAR (env[t], expectedEnv[t], 1e-12) << "frame " << t;

    // Mean tempogram: FFT sizes differ (1440 here, 1439 in numpy): 1e-9.
    const auto tg = ictus::meanTempogram (expectedEnv, 720);
    const auto expectedTg = fixture (name, "tempogram").toDoubles();
    ASSERT_EQ (tg.size(), expectedTg.size());
    for (std::size_t k = 0; k < tg.size(); ++k)
        ASSERT_NEAR (tg[k], expectedTg[k], 1e-9) << "lag " << k;

    // Tempo and beats: exact (discrete choices).
    const auto beats = ictus::beatTrack (expectedEnv);
    EXPECT_DOUBLE_EQ (beats.tempo, fixture (name, "tempo").toDoubles().at (0));
    const auto expectedBeats = fixture (name, "beats").toDoubles();
    ASSERT_EQ (beats.frames.size(), expectedBeats.size());
    for (std::size_t i = 0; i < beats.frames.size(); ++i)
    {
        EXPECT_EQ (beats.frames[i], int (expectedBeats[i])) << "beat " << i;
        EXPECT_DOUBLE_EQ (beats.seconds[i], expectedBeats[i] / 90.0);
    }
}

INSTANTIATE_TEST_SUITE_P (Cases, BeatsFixture, ::testing::Values ("steady128", "change100to140", "noise", "short5s"));
