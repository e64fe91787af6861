#include "PluginEditor.h"

#include "ExportJob.h"
#include "RestPose.h"

namespace ictus
{

IctusEditor::IctusEditor (IctusProcessor& p)
    : IctusEditor (p, p.wrapperType == juce::AudioProcessor::wrapperType_Standalone)
{
}

IctusEditor::IctusEditor (IctusProcessor& p, bool standaloneControls)
    : juce::AudioProcessorEditor (p), ictus (p), standalone (standaloneControls)
{
    const auto remembered = p.editorSize(); // read first: the resize limits below resize (and remember) already
    addControls();
    attachParameters();
    setResizable (true, true);
    setResizeLimits (480, 380, 3840, 2160);
    setSize (remembered.getWidth() >= 480 ? remembered.getWidth() : 720,
             remembered.getHeight() >= 380 ? remembered.getHeight() : 560);
    refresh();
    startTimerHz (60);
}

IctusEditor::~IctusEditor()
{
    stopTimer();
}

void IctusEditor::addControls()
{
    for (auto* c : std::initializer_list<juce::Component*> { &view, &timeline, &steps, &guidance, &seed, &smoothing,
                                                             &hostTempo, &refine, &modelButton, &gltfButton, &mp4Button,
                                                             &beatsButton, &cancelButton, &status, &progressBar })
        addAndMakeVisible (c);
    if (standalone)
        addAndMakeVisible (openButton), addAndMakeVisible (playButton);
    hostTempo.setTooltip (
        "Follow the host's tempo and bars instead of the beats the model finds (for music played to the grid)");
    refine.setTooltip ("Once the host stops, conduct the motion made while it played again in whole windows (it "
                       "moves as fully as a take conducted in one piece); off: keep it as it was made live");
    beatsButton.setTooltip (
        "Write the beats the model follows: a list for ictus generate --beats, Audacity labels and a MIDI tempo map");
    modelButton.setTooltip ("Load an Ictus checkpoint or one of the authors' files (or drop one on the editor)");
    modelButton.onClick = [this] { chooseModel(); };
    gltfButton.onClick = [this] { exportMotion (false); };
    mp4Button.onClick = [this] { exportMotion (true); };
    beatsButton.onClick = [this] { chooseBeatsFile(); };
    cancelButton.onClick = [this] { ictus.exporter().cancel(); };
    openButton.onClick = [this] { openAudio(); };
    playButton.onClick = [this] { ictus.player().isPlaying() ? ictus.player().stop() : ictus.player().play(); };
    if (standalone)
    {
        timeline.onSeek = [this] (double seconds) { ictus.player().seek (seconds); };
        timeline.setMouseCursor (juce::MouseCursor::PointingHandCursor);
        timeline.setTooltip ("Click or drag to move the playhead");
    }
    timeline.setEmptyText (standalone ? "No audio yet: Open audio... (or drop a file here) and Play"
                                      : "No audio yet: play the track in the host, and the conductor follows it");
    status.setFont (juce::Font (14.0f));
    status.setMinimumHorizontalScale (1.0f); // too long: cut with an ellipsis, never squeezed
    progressBar.setPercentageDisplay (false);
}

void IctusEditor::attachParameters()
{
    auto& params = ictus.parameters();
    stepsAttachment = std::make_unique<SliderAttachment> (params, "steps", steps.slider);
    guidanceAttachment = std::make_unique<SliderAttachment> (params, "guidance", guidance.slider);
    seedAttachment = std::make_unique<SliderAttachment> (params, "seed", seed.slider);
    steps.slider.setSkewFactorFromMidPoint (100.0); // 0 (Auto)..1000: the usual 4..100 steps get most of the track
    smoothingAttachment = std::make_unique<ButtonAttachment> (params, "smoothing", smoothing);
    hostTempoAttachment = std::make_unique<ButtonAttachment> (params, "hostTempo", hostTempo);
    refineAttachment = std::make_unique<ButtonAttachment> (params, "refine", refine);
}

void IctusEditor::paint (juce::Graphics& g)
{
    g.fillAll (juce::Colour (0xff2b3038));
    if (dragOver)
    {
        g.setColour (TimelineStrip::generatedColour());
        g.drawRect (getLocalBounds(), 3);
    }
}

int IctusEditor::widthToFit (juce::Button& button, int height)
{
    if (auto* text = dynamic_cast<juce::TextButton*> (&button))
        return text->getBestWidthForHeight (height);
    juce::ToggleButton probe (button.getButtonText()); // measured by the look-and-feel, leaving the button alone
    probe.setLookAndFeel (&button.getLookAndFeel());
    probe.setSize (1, height);
    probe.changeWidthToFitText();
    probe.setLookAndFeel (nullptr);
    return probe.getWidth();
}

std::vector<juce::Button*> IctusEditor::buttons()
{
    std::vector<juce::Button*> list; // in reading order: the player, the settings and the model, the exports
    if (standalone)
        list = { &openButton, &playButton };
    list.insert (list.end(), { &smoothing, &hostTempo, &refine, &modelButton, &gltfButton, &mp4Button, &beatsButton,
                               &cancelButton });
    return list;
}

void IctusEditor::layOutControls (juce::Rectangle<int>& area)
{
    std::vector<LabelledSlider*> sliders { &steps, &guidance, &seed };
    std::vector<int> widths;
    for (auto* s : sliders)
        widths.push_back (s->minimumWidth());
    const auto sliderBounds = flowRows (area, widths, sliderRowHeight, 8, 240);
    for (size_t i = 0; i < sliders.size(); ++i)
        sliders[i]->setBounds (sliderBounds[i].reduced (0, 2));
    area.removeFromTop (2);
    const auto list = buttons();
    widths.clear();
    for (auto* b : list)
        widths.push_back (widthToFit (*b, buttonRowHeight - 6) + 8);
    const auto buttonBounds = flowRows (area, widths, buttonRowHeight, 4, 24);
    for (size_t i = 0; i < list.size(); ++i)
        list[i]->setBounds (buttonBounds[i].reduced (0, 3));
}

void IctusEditor::resized()
{
    auto area = getLocalBounds().reduced (6);
    layOutControls (area);
    auto bottom =
        area.removeFromBottom (24).withTrimmedRight (resizableCorner != nullptr ? 14 : 0); // clear of the resize handle
    progressBar.setBounds (bottom.removeFromRight (juce::jlimit (90, 180, bottom.getWidth() / 4)));
    status.setBounds (bottom.withTrimmedRight (6));
    area = area.withTrimmedTop (4).withTrimmedBottom (4);
    timeline.setBounds (area.removeFromBottom (juce::jlimit (28, 64, area.getHeight() / 6)));
    view.setBounds (area.withTrimmedBottom (4));
    ictus.setEditorSize (getWidth(), getHeight());
}

double IctusEditor::playheadSeconds (double motionSeconds) const
{
    if (standalone && ictus.player().loaded() && ! ictus.player().isPlaying())
        return ictus.player().positionSeconds(); // paused: where it would play on from (and where a click moved it)
    const auto t = ictus.transport();
    const double ahead =
        t.playing ? juce::jlimit (0.0, 0.5, (juce::Time::getMillisecondCounterHiRes() - t.stampMs) / 1000.0) : 0.0;
    return t.seconds >= 0.0 ? t.seconds + ahead : motionSeconds;
}

ViewFrame IctusEditor::currentFrame() const
{
    ViewFrame f;
    f.motion = ictus.shownMotion();
    const double seconds = playheadSeconds (f.motion->seconds());
    f.frame = juce::jmax (0.0, seconds * layout::motionFps);
    f.elapsed = juce::String (int (seconds) / 60) + ":"
                + juce::String (std::fmod (juce::jmax (0.0, seconds), 60.0), 1).paddedLeft ('0', 4);
    if (f.motion->frames == 0)
    {
        f.motion = std::make_shared<const Motion> (RestPose::at (juce::Time::getMillisecondCounterHiRes() / 1000.0));
        f.resting = true; // one frame: drawn whatever the playhead's frame
    }
    const auto t = ictus.transport();
    if (t.bpm > 0.0 && t.hasPpq)
    {
        const double ahead =
            t.playing ? juce::jlimit (0.0, 0.5, (juce::Time::getMillisecondCounterHiRes() - t.stampMs) / 1000.0) : 0.0;
        const double beat = t.ppq + ahead * t.bpm / 60.0;
        f.beatFlash = juce::jmax (0.0, 1.0 - (beat - std::floor (beat)) * (60.0 / t.bpm) / 0.15);
    }
    return f;
}

TimelineState IctusEditor::timelineState (double positionSeconds) const
{
    TimelineState s;
    s.beats = ictus.worker().followedBeats();
    s.capturedSeconds = double (ictus.timeline().end()) / CaptureTimeline::rate;
    s.generatedSeconds = ictus.worker().motion()->seconds();
    s.spanSeconds =
        juce::jmax (s.capturedSeconds, s.generatedSeconds, standalone ? ictus.player().lengthSeconds() : 0.0);
    s.positionSeconds = positionSeconds;
    if (const int draft = ictus.worker().refineFrom(); draft >= 0)
        s.draftSeconds = double (draft) / layout::motionFps;
    return s;
}

/** Adds a fact to the status line unless it is empty or already said there. */
static void addFact (juce::StringArray& facts, const juce::String& fact)
{
    for (const auto& f : facts)
        if (f.contains (fact))
            return;
    if (fact.isNotEmpty())
        facts.add (fact);
}

juce::String IctusEditor::composeStatus (const WorkerStatus& w, const ModelInfo& loaded) const
{
    const juce::String model (loaded.id), notice (w.notice);
    juce::StringArray facts;
    const bool noticeNamesModelOnly = notice == "Loaded model " + model; // says what "model: ..." says
    addFact (facts, juce::String (w.text));
    if (noticeNamesModelOnly || ! notice.contains (model))
        addFact (facts, "model: " + model);
    if (! noticeNamesModelOnly)
        addFact (facts, notice);
    addFact (facts, ictus.stateMessage());
    addFact (facts, editorMessage.isNotEmpty() ? editorMessage : ictus.exporter().message());
    if (ictus.droppedBlocks() > 0)
        addFact (facts, juce::String (ictus.droppedBlocks()) + " blocks dropped");
    return facts.joinIntoString ("  |  ");
}

void IctusEditor::updateProgress (const WorkerStatus& w)
{
    const bool exporting = ictus.exporter().running(), generating = w.state == WorkerStatus::State::generating;
    progressValue = exporting ? ictus.exporter().progress() : (generating ? double (w.progress) : 0.0);
    const auto percent = juce::String (juce::roundToInt (progressValue * 100.0)) + "%";
    progressBar.setTextToDisplay (exporting ? "Export " + percent : (generating ? percent : juce::String()));
    cancelButton.setEnabled (exporting);
    gltfButton.setEnabled (ExportJob::available() && ! exporting);
    mp4Button.setEnabled (ExportJob::available() && ! exporting);
}

void IctusEditor::refresh()
{
    auto frame = currentFrame();
    const auto state = timelineState (playheadSeconds (ictus.shownMotion()->seconds()));
    timeline.update (ictus.timeline(), state);
    view.show (std::move (frame));
    const auto w = ictus.worker().status();
    const auto model = ictus.worker().model(); // one read a frame (it locks and copies)
    status.setText (composeStatus (w, model), juce::dontSendNotification);
    status.setTooltip (status.getText());
    updateProgress (w);
    beatsButton.setEnabled (ExportJob::available() && state.beats->seconds.size() >= 2);
    showGuidanceFor (model);
    playButton.setButtonText (ictus.player().isPlaying() ? "Stop" : "Play");
}

void IctusEditor::showGuidanceFor (const ModelInfo& model)
{
    if (guidance.isEnabled() == model.usesGuidance && guidance.slider.getTooltip().isNotEmpty())
        return;
    guidance.setEnabled (model.usesGuidance);
    guidance.slider.setTooltip (model.usesGuidance
                                    ? "Classifier-free guidance: how strongly the motion follows the music (1 = none)"
                                    : "This model does not read Guidance: a distilled model has its guidance in its "
                                      "weights (the knob applies to models trained for guidance)");
    guidance.label.setTooltip (guidance.slider.getTooltip());
}

void IctusEditor::exportBeatsTo (const juce::File& target)
{
    editorMessage = ExportJob::exportBeats (target, *ictus.worker().followedBeats());
    refresh();
}

} // namespace ictus
