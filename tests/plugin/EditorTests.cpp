// The editor created directly (under Xvfb in CI): it follows the playhead, shows status, remembers its size,
// and renders a snapshot PNG.

#include "PluginEditor.h"
#include "PluginTestSupport.h"
#include "data/Presentation.h"

#include <gtest/gtest.h>

using namespace ictus;
using namespace ictus::test;

TEST (Editor, FollowsTheHostPlayheadNotTheClock)
{
    FakePlayHead head;
    auto p = playedProcessor (head, 3.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 90; }));
    head.playAt (44100, 44100); // the host moved back to 1 s and stopped
    head.info.setIsPlaying (false);
    juce::AudioBuffer<float> buffer (2, 512);
    buffer.clear();
    juce::MidiBuffer midi;
    p->processBlock (buffer, midi);
    IctusEditor editor (*p);
    EXPECT_NEAR (editor.currentFrame().frame, 30.0, 1.0e-6);
    EXPECT_FALSE (editor.currentFrame().beatOffsets.empty()) << "beat markers from the host tempo";
    editor.refresh();
    EXPECT_TRUE (editor.statusText().contains ("Ready")) << editor.statusText();
    p->setPlayHead (nullptr);
}

TEST (Editor, ShowsTheMotionPresentedAsGenerateWritesItWhileSmoothingIsOn)
{
    FakePlayHead head;
    auto p = playedProcessor (head, 3.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 90; }));
    const auto raw = p->worker().motion();
    IctusEditor editor (*p);
    const auto shown = editor.currentFrame().motion;
    EXPECT_EQ (shown->xy, presentMotion (*raw, Presentation {}).xy) << "smoothing is on by default";
    EXPECT_NE (shown->xy, raw->xy);
    EXPECT_EQ (editor.currentFrame().motion, shown) << "presented once, not once per painted frame";
    EXPECT_EQ (p->worker().presentedMotion(), shown) << "presented by the worker with the motion, not by the editor";
    auto* smoothing = p->parameters().getParameter ("smoothing");
    smoothing->setValueNotifyingHost (0.0f);
    EXPECT_EQ (editor.currentFrame().motion, raw) << "smoothing off: the motion as generated";
    p->setPlayHead (nullptr);
}

TEST (Editor, RemembersItsSize)
{
    auto p = makeProcessor();
    {
        IctusEditor editor (*p);
        editor.setSize (900, 640);
    }
    EXPECT_EQ (p->editorSize(), juce::Rectangle<int> (900, 640));
    IctusEditor again (*p);
    EXPECT_EQ (again.getWidth(), 900);
    EXPECT_EQ (again.getHeight(), 640);
}

TEST (Editor, EveryButtonLabelFitsOnOneLineFromTheSmallestToALargeSize)
{
    auto p = makeProcessor();
    IctusEditor editor (*p);
    for (const auto size : { juce::Point<int> (360, 300), juce::Point<int> (600, 400), juce::Point<int> (720, 560), juce::Point<int> (1600, 900) })
    {
        editor.setSize (size.x, size.y);
        int buttons = 0;
        for (auto* child : editor.getChildren())
            if (auto* b = dynamic_cast<juce::Button*> (child); b != nullptr && b->isVisible())
            {
                ++buttons;
                EXPECT_GE (b->getWidth(), IctusEditor::widthToFit (*b, b->getHeight())) << b->getButtonText() << " at " << size.x << " x " << size.y;
                EXPECT_TRUE (editor.getLocalBounds().contains (b->getBounds())) << b->getButtonText() << " outside the editor";
            }
        EXPECT_GE (buttons, 5);
    }
}

TEST (Editor, RendersASnapshotWithTheConductor)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (48000, 256);
    p->prepareToPlay (48000, 256);
    play (*p, &head, 48000, 256, 0, 2.0, 220.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 60; }));
    IctusEditor editor (*p);
    editor.refresh();
    const auto image = editor.createComponentSnapshot (editor.getLocalBounds());
    const auto file = juce::File (tempDir ("plugin-editor")).getChildFile ("editor.png");
    {
        juce::FileOutputStream out (file);
        ASSERT_TRUE (juce::PNGImageFormat().writeImageToStream (image, out));
    }
    std::printf ("[ snapshot ] %s\n", file.getFullPathName().toRawUTF8());
    int blue = 0;
    for (int y = 0; y < image.getHeight(); y += 2)
        for (int x = 0; x < image.getWidth(); x += 2)
        {
            const auto c = image.getPixelAt (x, y);
            blue += c.getBlue() > 200 && c.getRed() < 100 ? 1 : 0;
        }
    EXPECT_GT (blue, 50) << "the figure's blue limbs are drawn";
    p->setPlayHead (nullptr);
}

TEST (Editor, OpeningAndClosingWhileAudioRunsIsSafe)
{
    auto p = makeProcessor();
    FakePlayHead head;
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 64);
    p->prepareToPlay (44100, 64);
    std::atomic<bool> done { false };
    std::thread audio ([&] { play (*p, &head, 44100, 64, 0, 3.0, 440.0); done = true; });
    while (! done)
    {
        auto editor = std::unique_ptr<juce::AudioProcessorEditor> (p->createEditor());
        static_cast<IctusEditor*> (editor.get())->refresh();
        juce::Thread::sleep (5);
    }
    audio.join();
    p->setPlayHead (nullptr);
    SUCCEED();
}
