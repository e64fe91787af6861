// The editor's pictures for the documentation (scripts/editor-screenshot.sh): with ICTUS_EDITOR_SCREENSHOTS set to a
// folder, the plugin as a host loads it (the bundled model, $ICTUS_DEFAULT_MODEL) is snapshotted at rest, then while
// conducting the example piece (while the take is refined after the host stopped, then refined) at 720 x 480,
// 960 x 600 and 1600 x 1000, and with the Standalone's controls at the
// smallest size and 720 x 480. Skipped otherwise (ctest).

#include "PluginEditor.h"
#include "PluginTestSupport.h"

#include <gtest/gtest.h>

using namespace ictus;
using namespace ictus::test;

namespace
{
/** Writes the editor at a size as `name`.png in the folder. */
void snapshot (IctusEditor& editor, const juce::File& folder, int width, int height, const juce::String& name)
{
    editor.setSize (width, height);
    editor.refresh();
    const auto image = editor.createComponentSnapshot (editor.getLocalBounds());
    const auto file = folder.getChildFile (name + ".png");
    file.deleteFile();
    juce::FileOutputStream out (file);
    ASSERT_TRUE (out.openedOk() && juce::PNGImageFormat().writeImageToStream (image, out)) << file.getFullPathName();
    std::printf ("[ snapshot ] %s\n", file.getFullPathName().toRawUTF8());
}

/** Plays `seconds` of a file through the processor from its start, the play head following. */
void playFile (IctusProcessor& p, FakePlayHead& head, const juce::File& file, double seconds)
{
    juce::AudioFormatManager formats;
    formats.registerBasicFormats();
    std::unique_ptr<juce::AudioFormatReader> reader (formats.createReaderFor (file));
    ASSERT_NE (reader, nullptr) << file.getFullPathName();
    const double rate = reader->sampleRate;
    p.setRateAndBufferSizeDetails (rate, 512);
    p.prepareToPlay (rate, 512);
    juce::AudioBuffer<float> buffer (2, 512);
    juce::MidiBuffer midi;
    for (juce::int64 done = 0; done < juce::int64 (seconds * rate); done += 512)
    {
        reader->read (&buffer, 0, 512, done, true, true);
        head.playAt (done, rate);
        p.processBlock (buffer, midi);
    }
}
} // namespace

TEST (EditorScreenshot, WritesTheEditorAtRestAndConductingTheExamplePiece)
{
    const auto folder = juce::SystemStats::getEnvironmentVariable ("ICTUS_EDITOR_SCREENSHOTS", {});
    if (folder.isEmpty())
        GTEST_SKIP() << "set ICTUS_EDITOR_SCREENSHOTS to a folder (scripts/editor-screenshot.sh)";
    const juce::File out (folder);
    ASSERT_TRUE (out.createDirectory());
    if (juce::SystemStats::getEnvironmentVariable ("ICTUS_CACHE_DIR", {}).isEmpty())
        setenv ("ICTUS_CACHE_DIR", tempDir ("editor-screenshot-cache").c_str(), 1); // not the user's cache
    IctusProcessor p; // as a host makes it: the bundled model
    FakePlayHead head;
    p.setPlayHead (&head);
    ASSERT_TRUE (waitFor ([&] { return ! p.worker().model().path.empty(); }, 120000)) << p.worker().status().notice;
    IctusEditor editor (p, false);
    snapshot (editor, out, 720, 480, "editor-rest-720x480");
    playFile (p, head, juce::File (repoPath ("resources/example/example.ogg")), 14.0);
    ASSERT_TRUE (waitFor ([&] { return p.worker().motion()->seconds() >= 11.0; }, 300000)) << p.worker().status().text;
    juce::AudioBuffer<float> silence (2, 512);
    silence.clear();
    juce::MidiBuffer midi;
    head.playAt (juce::int64 (9.3 * p.getSampleRate()), p.getSampleRate());
    head.info.setIsPlaying (false); // stopped at 9.3 s: a stopped host's silence is not captured
    p.processBlock (silence, midi);
    const auto refining = [&] { return p.worker().status().text.rfind ("Refining", 0) == 0; };
    ASSERT_TRUE (waitFor (refining, 120000)) << p.worker().status().text;
    snapshot (editor, out, 960, 600, "editor-refining"); // the streamed take conducted again after the stop
    ASSERT_TRUE (waitFor ([&] { return p.worker().draftFrom() < 0 && ! refining(); }, 120000))
        << p.worker().status().text;
    snapshot (editor, out, 960, 600, "editor");
    snapshot (editor, out, 720, 480, "editor-720x480");
    snapshot (editor, out, 1600, 1000, "editor-1600x1000");
    IctusEditor standalone (p, true); // the Standalone's controls too, at the smallest size
    snapshot (standalone, out, 480, 380, "editor-standalone-480x380");
    snapshot (standalone, out, 720, 480, "editor-standalone-720x480");
    p.setPlayHead (nullptr);
}
