// (b) The built Ictus.vst3 loaded through JUCE's own VST3 hosting (AudioPluginFormatManager + VST3PluginFormat),
// as JUCE-based hosts load it: instantiate, prepare, process in realtime and offline over rates x blocks (c),
// wait for motion, save and restore state, open the editor under Xvfb and write a snapshot PNG.

#include "PluginState.h"
#include "ictus/Presentation.h"
#include "metrics/BeatConsistency.h"
#include "beats/Beats.h"
#include "metrics/MotionBeats.h"

#include <juce_audio_processors/juce_audio_processors.h>

#include <gtest/gtest.h>

#include <functional>

#include <X11/Xlib.h>
#include <X11/Xutil.h>

#include <cmath>

namespace
{
/** JUCE looks the window-manager atoms up only if they exist (WM_STATE, _NET_WM_STATE, ...); a bare Xvfb has no
    window manager to create them, so JUCE sent atom 0 and the X server answered BadAtom (a crash on opening the
    hosted editor). Creating them first, on a connection held open so the server does not reset, avoids that. */
void createWindowManagerAtoms()
{
    static Display* display = XOpenDisplay (nullptr);
    if (display == nullptr)
        return;
    for (const char* name : { "WM_PROTOCOLS", "WM_TAKE_FOCUS", "WM_DELETE_WINDOW", "_NET_WM_PING", "WM_CHANGE_STATE",
                              "WM_STATE", "_NET_WM_WINDOW_TYPE", "_NET_WM_STATE", "_NET_WM_STATE_HIDDEN" })
        XInternAtom (display, name, False);
    XSync (display, False);
}

class JuceEnvironment : public ::testing::Environment
{
public:
    void SetUp() override
    {
        createWindowManagerAtoms();
        cache = juce::File::createTempFile ("ictus-vst3-cache");
        cache.createDirectory();
        setenv ("ICTUS_CACHE_DIR", cache.getFullPathName().toRawUTF8(), 1);
        juce = std::make_unique<juce::ScopedJuceInitialiser_GUI>();
    }
    void TearDown() override
    {
        juce.reset();
        cache.deleteRecursively();
    }
    std::unique_ptr<juce::ScopedJuceInitialiser_GUI> juce;
    juce::File cache;
};
const auto* environment = ::testing::AddGlobalTestEnvironment (new JuceEnvironment);

class PlayHead : public juce::AudioPlayHead
{
public:
    juce::Optional<PositionInfo> getPosition() const override { return info; }
    PositionInfo info;
};

/** The bundle, found through the build (ICTUS_VST3_BUNDLE). */
juce::File bundle()
{
    return juce::File (ICTUS_VST3_BUNDLE);
}

/** Loads the plugin; fails the test with the host's message when it cannot. */
std::unique_ptr<juce::AudioPluginInstance> load (double rate, int block)
{
    juce::AudioPluginFormatManager formats;
    formats.addFormat (new juce::VST3PluginFormat());
    juce::OwnedArray<juce::PluginDescription> types;
    juce::VST3PluginFormat vst3;
    vst3.findAllTypesForFile (types, bundle().getFullPathName());
    if (types.isEmpty())
        return nullptr;
    juce::String error;
    auto instance = formats.createPluginInstance (*types[0], rate, block, error);
    EXPECT_TRUE (instance != nullptr) << error;
    return instance;
}

/** Music with clear beats: a 440 Hz tone with a click every half second (120 bpm). */
float music (juce::int64 sample, double rate)
{
    const double t = double (sample) / rate;
    const double click =
        std::fmod (t, 0.5) < 0.01 ? (std::fmod (t, 2.0) < 0.01 ? 0.8 : 0.4) : 0.0; // 4/4: the downbeat louder
    return float (0.3 * std::sin (2.0 * juce::MathConstants<double>::pi * 440.0 * t) + click);
}

/** Plays seconds of music through the instance, the play head following, paced at real time unless offline;
    false if any output changed. */
bool process (juce::AudioPluginInstance& plugin, PlayHead& head, double rate, int block, double seconds,
              bool paced = false, double beatOffset = 0.0)
{
    const double startMs = juce::Time::getMillisecondCounterHiRes();
    juce::AudioBuffer<float> buffer (2, block);
    juce::MidiBuffer midi;
    bool unchanged = true;
    const auto total = juce::int64 (seconds * rate);
    for (juce::int64 done = 0; done < total; done += block)
    {
        for (int c = 0; c < 2; ++c)
            for (int i = 0; i < block; ++i)
                buffer.setSample (c, i, music (done + i, rate));
        head.info = {};
        head.info.setTimeInSamples (done);
        head.info.setIsPlaying (true);
        head.info.setBpm (120.0);
        head.info.setPpqPosition ((double (done) / rate - beatOffset) * 2.0);
        plugin.processBlock (buffer, midi);
        for (int i = 0; i < block && unchanged; ++i)
            unchanged =
                buffer.getSample (0, i) == music (done + i, rate) && buffer.getSample (1, i) == music (done + i, rate);
        const double aheadMs =
            double (done + block) / rate * 1000.0 - (juce::Time::getMillisecondCounterHiRes() - startMs);
        if (paced && aheadMs > 2.0)
            juce::Thread::sleep (int (aheadMs));
    }
    return unchanged;
}

/** The plugin's saved state, parsed. */
ictus::PluginState stateOf (juce::AudioPluginInstance& plugin)
{
    juce::MemoryBlock data, component;
    plugin.getStateInformation (data); // JUCE's VST3 host wraps the component state in XML, base64
    if (auto xml = juce::AudioProcessor::getXmlFromBinary (data.getData(), int (data.getSize())))
        if (auto* c = xml->getChildByName ("IComponent"))
            component.fromBase64Encoding (c->getAllSubText());
    ictus::PluginState s;
    juce::String error;
    EXPECT_TRUE (ictus::PluginState::read (component.getData(), component.getSize(), s, error)) << error;
    return s;
}

/** Waits, running the message loop, until the plugin's saved motion has `frames` frames. */
int waitForMotion (juce::AudioPluginInstance& plugin, int frames, int timeoutMs = 180000)
{
    const auto end = juce::Time::getMillisecondCounter() + juce::uint32 (timeoutMs);
    int have = 0;
    while ((have = stateOf (plugin).motion.frames) < frames && juce::Time::getMillisecondCounter() < end)
        juce::MessageManager::getInstance()->runDispatchLoopUntil (50);
    return have;
}
/** Loads the plugin at 48 kHz / 512, plays whole seconds of music through it and waits for their motion. */
std::unique_ptr<juce::AudioPluginInstance>
playedFor (PlayHead& head, int seconds, const std::function<void (juce::AudioPluginInstance&)>& setUp = {},
           double beatOffset = 0.0, bool paced = false)
{
    auto plugin = load (48000, 512);
    if (plugin == nullptr)
        return nullptr;
    if (setUp)
        setUp (*plugin);
    plugin->setPlayHead (&head);
    plugin->prepareToPlay (48000, 512);
    process (*plugin, head, 48000, 512, seconds, paced, beatOffset);
    EXPECT_EQ (waitForMotion (*plugin, 30 * seconds), 30 * seconds);
    return plugin;
}
} // namespace

TEST (Vst3, TheBundleIsFoundAndDescribed)
{
    ASSERT_TRUE (bundle().isDirectory()) << bundle().getFullPathName();
    juce::OwnedArray<juce::PluginDescription> types;
    juce::VST3PluginFormat().findAllTypesForFile (types, bundle().getFullPathName());
    ASSERT_EQ (types.size(), 1);
    EXPECT_EQ (types[0]->name, "Ictus");
    EXPECT_FALSE (types[0]->isInstrument);
}

TEST (Vst3, TheBundledDefaultModelIsLoadedWithoutSetUp)
{
    const auto model = bundle().getChildFile ("Contents/Resources/default.ictus");
    ASSERT_TRUE (model.existsAsFile()) << "the build copies resources/models/default.ictus into the bundle";
    PlayHead head;
    auto plugin = playedFor (head, 1);
    ASSERT_TRUE (plugin != nullptr);
    const auto end = juce::Time::getMillisecondCounter() + 60000; // the model loads on the worker thread
    auto state = stateOf (*plugin);
    while (state.modelPath.isEmpty() && juce::Time::getMillisecondCounter() < end)
    {
        juce::MessageManager::getInstance()->runDispatchLoopUntil (50);
        state = stateOf (*plugin);
    }
    EXPECT_EQ (juce::File (state.modelPath), model) << "model " << state.modelId << " from " << state.modelPath;
    EXPECT_EQ (state.modelHash.length(), 64) << "the checkpoint's SHA-256";
    plugin->setPlayHead (nullptr);
}

class Vst3RateBlock : public ::testing::TestWithParam<std::tuple<double, int>>
{
};

TEST_P (Vst3RateBlock, ProcessesRealtimeAndOfflineAndGeneratesMotion)
{
    const auto [rate, block] = GetParam();
    for (bool offline : { false, true })
    {
        auto plugin = load (rate, block);
        ASSERT_TRUE (plugin != nullptr);
        EXPECT_EQ (plugin->getLatencySamples(), 0);
        PlayHead head;
        plugin->setPlayHead (&head);
        plugin->setNonRealtime (offline);
        plugin->prepareToPlay (rate, block);
        EXPECT_TRUE (process (*plugin, head, rate, block, 2.0, ! offline)) << "audio passes through unchanged";
        // Whole blocks are processed: the music lasts ceil(2 s / block) blocks.
        const double played = std::ceil (2.0 * rate / block) * block / rate;
        const int frames = int (std::floor (played * 30.0 + 1.0e-9));
        EXPECT_EQ (waitForMotion (*plugin, frames), frames) << (offline ? "offline" : "realtime");
        plugin->releaseResources();
        plugin->setPlayHead (nullptr);
    }
}

INSTANTIATE_TEST_SUITE_P (Vst3, Vst3RateBlock,
                          ::testing::Combine (::testing::Values (44100.0, 48000.0, 96000.0),
                                              ::testing::Values (1, 64, 512, 4096)));

namespace
{
/** The beat consistency of the shown motion's beats (smoothed, limbs held, as the editor shows it) to the 120 bpm
    grid that starts at `first` seconds, and to the same grid a quarter second later (between its beats). */
std::pair<ictus::BeatConsistencyBoth, ictus::BeatConsistencyBoth> gridScores (juce::AudioPluginInstance& plugin,
                                                                              double first, const char* label)
{
    const auto raw = stateOf (plugin).motion;
    EXPECT_EQ (raw.frames, 600);
    const auto beats = ictus::motionBeats (ictus::presentMotion (raw, {}));
    std::vector<double> grid, between;
    for (double t = first; t < 19.5; t += 0.5)
    {
        grid.push_back (t);
        between.push_back (t + 0.25);
    }
    const auto on = ictus::beatConsistencyCorrected (grid, beats.seconds),
               off = ictus::beatConsistencyCorrected (between, beats.seconds);
    std::printf ("%s: %zu motion beats: BC music->motion %.3f, motion->music %.3f; a quarter second later %.3f, %.3f\n",
                 label, beats.seconds.size(), on.musicToMotion.score, on.motionToMusic.score, off.musicToMotion.score,
                 off.motionToMusic.score);
    return { on, off };
}
} // namespace

TEST (Vst3, TheMotionsBeatsFallOnTheMusicsBeats)
{
    // 20 s of the 120 bpm click music (4/4, downbeats louder) through the bundled default model: the beats of the
    // motion as the editor shows it (smoothed, limbs held; its speed minima, as the metric takes them) must lie
    // clearly closer to the clicks than to the off-beats between them (for motion that ignored the music both would
    // score alike). The saved motion is the raw samples, whose per-frame noise adds speed minima (on the synthetic
    // test split: BC 0.56 raw, 0.72 shown). Without accents the bar decoder used to choose 6 and this model's motion
    // fell between the clicks (raw: 0.37 / 0.47 on the clicks against 0.38 / 0.48 on the off-beats).
    PlayHead head;
    auto plugin = playedFor (head, 20);
    ASSERT_TRUE (plugin != nullptr);
    const auto [onClicks, onOffBeats] = gridScores (*plugin, 0.5, "clicks");
    EXPECT_GT (onClicks.motionToMusic.score, onOffBeats.motionToMusic.score + 0.15)
        << "motion beats fall on clicks, not between";
    EXPECT_GT (onClicks.musicToMotion.score, onOffBeats.musicToMotion.score + 0.1)
        << "clicks have motion beats, off-beats fewer";
    plugin->setPlayHead (nullptr);
}

TEST (Vst3, WithHostTempoOnTheMotionFollowsTheHostsBeatsNotTheMusics)
{
    // The same 120 bpm clicks, but the host's beats a quarter of a second later, between the clicks (music not
    // played to the grid): with "Host tempo" on, the motion's beats fall on the host's beats.
    PlayHead head;
    auto plugin = playedFor (
        head, 20,
        [] (juce::AudioPluginInstance& p)
        {
            for (auto* parameter : p.getParameters())
                if (parameter->getName (32) == "Host tempo")
                    parameter->setValueNotifyingHost (1.0f);
        },
        0.25);
    ASSERT_TRUE (plugin != nullptr);
    const auto [onHost, onClicks] = gridScores (*plugin, 0.75, "host's beats");
    EXPECT_GT (onHost.motionToMusic.score, onClicks.motionToMusic.score + 0.15)
        << "motion beats fall on the host's beats";
    EXPECT_GT (onHost.musicToMotion.score, onClicks.musicToMotion.score + 0.1)
        << "the host's beats have motion beats, the clicks fewer";
    plugin->setPlayHead (nullptr);
}

TEST (Vst3, SavedStateRestoresInANewInstance)
{
    PlayHead head;
    auto a = playedFor (head, 3);
    ASSERT_TRUE (a != nullptr);
    a->getParameters()[0]->setValueNotifyingHost (0.25f);
    juce::MemoryBlock saved;
    a->getStateInformation (saved);
    const auto original = stateOf (*a);
    a->setPlayHead (nullptr);

    auto b = load (48000, 512);
    ASSERT_TRUE (b != nullptr);
    b->setStateInformation (saved.getData(), int (saved.getSize()));
    const auto restored = stateOf (*b);
    EXPECT_EQ (restored.motion.xy, original.motion.xy);
    EXPECT_EQ (restored.instanceId, original.instanceId);
    // The host's cached parameter values update asynchronously; the restored plugin's own state is what counts.
    EXPECT_TRUE (restored.parameters.isEquivalentTo (original.parameters));
}

namespace
{
/** Grabs a screen rectangle from the X server (Xvfb in CI) as a JUCE image. */
juce::Image grabScreen (juce::Rectangle<int> area)
{
    Display* display = XOpenDisplay (nullptr);
    if (display == nullptr)
        return {};
    XImage* x = XGetImage (display, DefaultRootWindow (display), area.getX(), area.getY(), (unsigned) area.getWidth(),
                           (unsigned) area.getHeight(), AllPlanes, ZPixmap);
    juce::Image image (juce::Image::RGB, area.getWidth(), area.getHeight(), true);
    if (x != nullptr)
    {
        for (int py = 0; py < area.getHeight(); ++py)
            for (int px = 0; px < area.getWidth(); ++px)
            {
                const auto v = XGetPixel (x, px, py);
                image.setPixelAt (px, py,
                                  juce::Colour (juce::uint8 ((v >> 16) & 0xff), juce::uint8 ((v >> 8) & 0xff),
                                                juce::uint8 (v & 0xff)));
            }
        XDestroyImage (x);
    }
    XCloseDisplay (display);
    return image;
}
} // namespace

TEST (Vst3, TheEditorOpensUnderXvfbAndIsSnapshot)
{
    if (juce::SystemStats::getEnvironmentVariable ("DISPLAY", {}).isEmpty())
        GTEST_SKIP() << "no X display (run under xvfb-run, as ctest does)";
    auto plugin = load (44100, 512);
    ASSERT_TRUE (plugin != nullptr);
    PlayHead head;
    plugin->setPlayHead (&head);
    plugin->prepareToPlay (44100, 512);
    process (*plugin, head, 44100, 512, 3.0);
    ASSERT_EQ (waitForMotion (*plugin, 90), 90);
    std::unique_ptr<juce::AudioProcessorEditor> editor (plugin->createEditorIfNeeded());
    ASSERT_TRUE (editor != nullptr);
    editor->setTopLeftPosition (0, 0);
    editor->addToDesktop (0);
    editor->setVisible (true);
    std::atomic<bool> stop { false };
    std::thread audio (
        [&]
        {
            while (! stop)
                process (*plugin, head, 44100, 512, 0.05);
        }); // audio keeps running
    juce::MessageManager::getInstance()->runDispatchLoopUntil (2000);
    const auto shot = grabScreen (editor->getScreenBounds());
    const auto file = juce::File::getCurrentWorkingDirectory().getChildFile ("plugin-editor-vst3.png");
    {
        file.deleteFile();
        juce::FileOutputStream out (file);
        ASSERT_TRUE (juce::PNGImageFormat().writeImageToStream (shot, out));
    }
    std::printf ("[ snapshot ] %s (%d x %d)\n", file.getFullPathName().toRawUTF8(), shot.getWidth(), shot.getHeight());
    juce::Colour first = shot.getPixelAt (0, 0);
    int different = 0;
    for (int y = 0; y < shot.getHeight(); y += 4)
        for (int x = 0; x < shot.getWidth(); x += 4)
            different += shot.getPixelAt (x, y) != first ? 1 : 0;
    EXPECT_GT (different, 100) << "the editor drew something";
    editor.reset(); // closing while audio runs
    stop = true;
    audio.join();
    plugin->setPlayHead (nullptr);
}
