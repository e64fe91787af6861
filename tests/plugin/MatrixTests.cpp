// (c) The processor over host rates 44.1, 48 and 96 kHz and blocks 1, 64, 512 and 4096, realtime and offline.

#include "PluginTestSupport.h"

#include <gtest/gtest.h>

using namespace ictus;
using namespace ictus::test;

class RateBlock : public ::testing::TestWithParam<std::tuple<double, int, bool>>
{
};

TEST_P (RateBlock, PassesThroughCapturesEveryBlockAndGenerates)
{
    const auto [rate, block, offlineParam] = GetParam();
    const bool offline = offlineParam; // a copy the lambda below can capture (C++17 lambdas cannot capture a binding)
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (rate, block);
    p->setNonRealtime (offline);
    p->prepareToPlay (rate, block);
    // The test feeds faster than real time; in realtime mode it drains now and then, as real time would allow.
    int blocks = 0;
    EXPECT_TRUE (play (*p, &head, rate, block, 0, 2.0, 440.0, 2,
                       [&]
                       {
                           if (! offline && ++blocks % 4096 == 0)
                               p->writer().drain();
                       }));
    p->writer().drain();
    EXPECT_EQ (p->droppedBlocks(), 0);
    EXPECT_NEAR (double (p->timeline().end()) / CaptureTimeline::rate, 2.0, 0.001);
    EXPECT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 60; })) << p->worker().motion()->frames;
    p->setPlayHead (nullptr);
}

INSTANTIATE_TEST_SUITE_P (Processor, RateBlock,
                          ::testing::Combine (::testing::Values (44100.0, 48000.0, 96000.0),
                                              ::testing::Values (1, 64, 512, 4096), ::testing::Bool()));
