// The editor created directly (under Xvfb in CI): it follows the playhead, shows status, remembers its size,
// and renders a snapshot PNG.

#include "PluginEditor.h"
#include "PluginTestSupport.h"
#include "RestPose.h"
#include "ictus/Presentation.h"

#include <gtest/gtest.h>

#include <map>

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
    EXPECT_GT (editor.currentFrame().beatFlash, 0.9) << "on the host's beat (1 s at 120 bpm): the frame flashes";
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

namespace
{
/** How many of every other pixel (in both directions) are the figure's blue. */
int bluePixels (const juce::Image& image)
{
    int blue = 0;
    for (int y = 0; y < image.getHeight(); y += 2)
        for (int x = 0; x < image.getWidth(); x += 2)
        {
            const auto c = image.getPixelAt (x, y);
            blue += c.getBlue() > 200 && c.getRed() < 100 ? 1 : 0;
        }
    return blue;
}

/** The editor's conductor view. */
ConductorView* viewOf (IctusEditor& editor)
{
    for (auto* child : editor.getChildren())
        if (auto* view = dynamic_cast<ConductorView*> (child))
            return view;
    return nullptr;
}

/** The editor's visible direct children. */
std::vector<juce::Component*> visibleChildren (IctusEditor& editor)
{
    std::vector<juce::Component*> shown;
    for (auto* child : editor.getChildren())
        if (child->isVisible())
            shown.push_back (child);
    return shown;
}

/** Checks every control's bounds at one size: inside the editor, overlapping none, none narrower than it needs. */
void expectLaidOut (IctusEditor& editor, const std::string& where)
{
    const auto children = visibleChildren (editor);
    std::map<int, int> buttonsPerRow;
    int sliders = 0;
    for (size_t i = 0; i < children.size(); ++i)
    {
        auto* c = children[i];
        const auto name = where + ": " + c->getName().toStdString() + " " + c->getBounds().toString().toStdString();
        EXPECT_TRUE (editor.getLocalBounds().contains (c->getBounds())) << name << " outside the editor";
        for (size_t j = i + 1; j < children.size(); ++j)
            EXPECT_FALSE (c->getBounds().intersects (children[j]->getBounds()))
                << name << " overlaps " << children[j]->getBounds().toString();
        if (dynamic_cast<juce::ResizableCornerComponent*> (c) != nullptr)
            continue; // the resize handle: only overlapping nothing (checked with the others)
        if (auto* b = dynamic_cast<juce::Button*> (c))
        {
            EXPECT_GE (b->getWidth(), IctusEditor::widthToFit (*b, b->getHeight()))
                << name << " " << b->getButtonText();
            ++buttonsPerRow[b->getY()];
        }
        else if (auto* s = dynamic_cast<LabelledSlider*> (c))
        {
            ++sliders;
            EXPECT_GE (s->getWidth(), s->minimumWidth()) << name << " " << s->label.getText();
            EXPECT_GE (s->trackWidth(), LabelledSlider::minimumTrack) << name << " " << s->label.getText();
        }
        else
            EXPECT_GE (c->getWidth(), 90) << name;
        EXPECT_GE (c->getHeight(), 20) << name;
    }
    EXPECT_EQ (sliders, 3) << where << ": steps, guidance, seed";
    int buttons = 0, fewest = 1000, most = 0;
    for (const auto& [y, count] : buttonsPerRow)
        fewest = std::min (fewest, count), most = std::max (most, count), buttons += count;
    EXPECT_GE (buttons, 8) << where << ": smoothing, host tempo, refine, the model, three exports and cancel";
    EXPECT_LE (most - fewest, 1) << where << ": the button rows are balanced (no button alone on a row)";
}
} // namespace

TEST (Editor, ControlsGetTheWidthTheyNeedAndNeverOverlapFromTheSmallestToALargeSize)
{
    auto p = makeProcessor();
    for (const bool standalone : { false, true })
    {
        IctusEditor editor (*p, standalone);
        auto* constrainer = editor.getConstrainer();
        ASSERT_NE (constrainer, nullptr);
        for (const auto size : { juce::Point<int> (constrainer->getMinimumWidth(), constrainer->getMinimumHeight()),
                                 juce::Point<int> (720, 480), juce::Point<int> (1600, 1000) })
        {
            editor.setSize (size.x, size.y);
            ASSERT_EQ (editor.getWidth(), size.x);
            const auto where = std::string (standalone ? "Standalone" : "plugin") + " at " + std::to_string (size.x)
                               + " x " + std::to_string (size.y);
            expectLaidOut (editor, where);
            ASSERT_NE (viewOf (editor), nullptr);
            EXPECT_GE (viewOf (editor)->getHeight(), 120) << where << ": room for the conductor";
        }
    }
}

TEST (Editor, ScalesWithTheHostsScaleFactorAndDrawsTheConductorAtItsPixelDensity)
{
    auto p = makeProcessor();
    IctusEditor editor (*p);
    editor.setSize (720, 480);
    editor.setScaleFactor (2.0f);
    EXPECT_TRUE (editor.getTransform() == juce::AffineTransform::scale (2.0f)) << "the whole editor is scaled";
    EXPECT_EQ (editor.getWidth(), 720) << "laid out in logical pixels";
    auto* view = viewOf (editor);
    ASSERT_NE (view, nullptr);
    const auto image = editor.createComponentSnapshot (editor.getLocalBounds(), true, 2.0f);
    EXPECT_EQ (image.getWidth(), 1440);
    EXPECT_EQ (view->renderedSize(), juce::Point<int> (view->getWidth() * 2, view->getHeight() * 2))
        << "the figure rendered at 2 pixels a point, not enlarged";
    expectLaidOut (editor, "at scale 2");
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
    EXPECT_GT (bluePixels (image), 50) << "the figure's blue limbs are drawn";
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
    std::thread audio (
        [&]
        {
            play (*p, &head, 44100, 64, 0, 3.0, 440.0);
            done = true;
        });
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

TEST (Editor, DrawsTheConductorAtRestBreathingBeforeAnyMotionThenTheMotionAsItArrives)
{
    const auto exhaled = RestPose::at (0.0), inhaled = RestPose::at (0.5 * RestPose::breathSeconds);
    for (int i = 0; i < layout::joints * 2; ++i)
        EXPECT_FLOAT_EQ (exhaled.xy[size_t (i)], RestPose::mean()[i]) << "the mean pose, breathed out";
    EXPECT_LT (inhaled.y (0, 5), exhaled.y (0, 5) - 0.004f) << "the shoulders rise breathing in";
    EXPECT_EQ (inhaled.y (0, 11), exhaled.y (0, 11)) << "the hips stay";
    FakePlayHead head;
    auto p = makeProcessor();
    p->setPlayHead (&head);
    p->setRateAndBufferSizeDetails (44100, 512);
    p->prepareToPlay (44100, 512);
    IctusEditor editor (*p);
    const auto rest = editor.currentFrame();
    ASSERT_TRUE (rest.resting);
    ASSERT_EQ (rest.motion->frames, 1);
    for (int i = 0; i < layout::joints * 2; ++i)
        EXPECT_NEAR (rest.motion->xy[size_t (i)], RestPose::mean()[i], 0.01f);
    juce::Image canvas (juce::Image::ARGB, 200, 200, true);
    ConductorView::renderFigure (canvas, rest);
    EXPECT_GT (bluePixels (canvas), 20) << "a conductor, not a blank rectangle";
    play (*p, &head, 44100, 512, 0, 1.0, 440.0);
    ASSERT_TRUE (waitFor ([&] { return p->worker().motion()->frames == 30; }));
    EXPECT_FALSE (editor.currentFrame().resting);
    EXPECT_EQ (editor.currentFrame().motion, p->shownMotion()) << "the generated motion replaced the rest pose";
    p->setPlayHead (nullptr);
}

TEST (Editor, ADroppedModelFileIsLoadedAndADroppedAudioFileOpensInTheStandalone)
{
    auto p = makeProcessor();
    IctusEditor plugin (*p, false), standalone (*p, true);
    const auto dir = juce::File (tempDir ("editor-drop"));
    const auto model = dir.getChildFile ("other.ictus"), audio = dir.getChildFile ("piece.wav"),
               text = dir.getChildFile ("notes.txt");
    writeTestWav (audio, 1.0);
    EXPECT_TRUE (plugin.isInterestedInFileDrag ({ model.getFullPathName() }));
    EXPECT_FALSE (plugin.isInterestedInFileDrag ({ audio.getFullPathName() }))
        << "a plugin's audio comes from the host";
    EXPECT_FALSE (plugin.isInterestedInFileDrag ({ text.getFullPathName() }));
    EXPECT_TRUE (standalone.isInterestedInFileDrag ({ text.getFullPathName(), audio.getFullPathName() }));
    plugin.filesDropped ({ model.getFullPathName() }, 10, 10);
    EXPECT_TRUE (waitFor (
        [&]
        {
            plugin.refresh();
            return plugin.statusText().contains ("other.ictus: not a model (test loader)");
        }))
        << plugin.statusText();
    standalone.filesDropped ({ text.getFullPathName(), audio.getFullPathName() }, 10, 10);
    EXPECT_TRUE (waitFor ([&] { return p->player().loaded(); })) << "the Standalone's player opened the dropped file";
    EXPECT_NEAR (p->player().lengthSeconds(), 1.0, 0.01);
}

namespace
{
/** How many times `fact` is in `text`. */
int occurrences (const juce::String& text, const juce::String& fact)
{
    int count = 0;
    for (int at = text.indexOf (fact); at >= 0; at = text.indexOf (at + 1, fact))
        ++count;
    return count;
}
} // namespace

TEST (Editor, TheStatusLineSaysEachFactOnce)
{
    auto p = makeProcessor (namedGenerators());
    IctusEditor editor (*p);
    p->loadModel ("/models/test.ictus");
    ASSERT_TRUE (waitFor ([&] { return p->worker().model().id == "diffusion-conductor:test.ictus"; }));
    editor.refresh();
    EXPECT_EQ (occurrences (editor.statusText(), "diffusion-conductor:test.ictus"), 1) << editor.statusText();
    EXPECT_EQ (occurrences (editor.statusText(), "Listening"), 1) << editor.statusText();
    p->loadModel ("/models/notes.txt");
    ASSERT_TRUE (waitFor (
        [&]
        {
            editor.refresh();
            return editor.statusText().contains ("Model refused");
        }));
    EXPECT_EQ (occurrences (editor.statusText(), "diffusion-conductor:test.ictus"), 1) << editor.statusText();
    EXPECT_TRUE (editor.statusText().contains ("not a checkpoint")) << editor.statusText();
}

TEST (Editor, TheGuidanceKnobIsActiveOnlyWhileTheModelReadsIt)
{
    auto p = makeProcessor (namedGenerators());
    IctusEditor editor (*p);
    editor.refresh();
    EXPECT_FALSE (editor.guidanceActive()) << "the procedural stand-in reads no guidance";
    p->loadModel ("/models/guided.ictus");
    EXPECT_TRUE (waitFor (
        [&]
        {
            editor.refresh();
            return editor.guidanceActive();
        }));
    p->loadModel ("/models/test.ictus"); // a distilled model, say: its guidance is in its weights
    EXPECT_TRUE (waitFor (
        [&]
        {
            editor.refresh();
            return ! editor.guidanceActive();
        }));
}
