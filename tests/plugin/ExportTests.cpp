// Export from the plugin in the background (when the build has the exporters): a .glb and an MP4 of the motion.

#include "PluginTestSupport.h"

#include <gtest/gtest.h>

using namespace ictus;
using namespace ictus::test;

TEST (Export, WritesGlbAndMp4InTheBackground)
{
    if (! ExportJob::available())
        GTEST_SKIP() << "this build has no exporters (ICTUS_PLUGIN_LINK_ENGINE=OFF)";
    FakePlayHead head;
    auto p = playedProcessor (head, 2.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 60; }));
    const auto dir = juce::File (tempDir ("plugin-export"));
    for (bool video : { false, true })
    {
        const auto file = dir.getChildFile (video ? "motion.mp4" : "motion.glb");
        ASSERT_TRUE (p->startExport (file, video));
        ASSERT_TRUE (waitFor ([&] { return ! p->exporter().running(); }, 60000));
        EXPECT_TRUE (p->exporter().message().startsWith ("Exported")) << p->exporter().message();
        EXPECT_GT (file.getSize(), 1000) << file.getFullPathName();
    }
    p->setPlayHead (nullptr);
}

TEST (Export, CancellingLeavesNoFile)
{
    if (! ExportJob::available())
        GTEST_SKIP() << "this build has no exporters (ICTUS_PLUGIN_LINK_ENGINE=OFF)";
    auto p = makeProcessor();
    Motion m;
    m.frames = 30 * 120; // two minutes: long enough to cancel
    for (int f = 0; f < m.frames; ++f)
        m.xy.insert (m.xy.end(), ProceduralGenerator::restPose(), ProceduralGenerator::restPose() + layout::joints * 2);
    p->worker().setMotion (m);
    const auto file = juce::File (tempDir ("plugin-export-cancel")).getChildFile ("long.mp4");
    ASSERT_TRUE (p->startExport (file, true));
    p->exporter().cancel();
    ASSERT_TRUE (waitFor ([&] { return ! p->exporter().running(); }, 60000));
    EXPECT_FALSE (file.existsAsFile());
    EXPECT_TRUE (p->exporter().message().contains ("cancelled")) << p->exporter().message();
}
