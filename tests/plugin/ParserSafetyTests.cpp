// What tests/fuzz found in the plugin's readers of outside bytes, kept as tests: a capture cache with an absurd length
// is refused before any size is computed from it (it overflowed).

#include "CaptureTimeline.h"
#include "TestSupport.h"

#include <juce_core/juce_core.h>

#include <gtest/gtest.h>

#include <limits>

using namespace ictus;

TEST (ParserSafety, ACaptureCacheWithAnAbsurdLengthIsRefusedWithoutComputingItsSize)
{
    const auto file = juce::File (test::tempDir ("absurd-cache")).getChildFile ("capture-x.bin");
    for (const juce::int64 length :
         { std::numeric_limits<juce::int64>::max(), juce::int64 (1) << 62, juce::int64 (-1) })
    {
        juce::MemoryOutputStream out;
        out.writeInt (0x49435443); // "ICTC", as CaptureTimeline writes it
        out.writeInt (CaptureTimeline::rate);
        out.writeInt64 (length);
        out.writeInt64 (0);
        ASSERT_TRUE (file.replaceWithData (out.getData(), out.getDataSize()));
        CaptureTimeline timeline;
        EXPECT_FALSE (timeline.load (file)) << length;
        EXPECT_EQ (timeline.end(), 0);
    }
}
