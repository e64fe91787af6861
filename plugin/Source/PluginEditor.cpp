#include "PluginEditor.h"

#include "ExportJob.h"

namespace ictus
{

IctusEditor::IctusEditor (IctusProcessor& p) : juce::AudioProcessorEditor (p), ictus (p)
{
    const auto remembered = p.editorSize(); // read first: the resize limits below resize (and remember) already
    standalone = p.wrapperType == juce::AudioProcessor::wrapperType_Standalone;
    addAndMakeVisible (view);
    addAndMakeVisible (beatStrip);
    addSlider (steps, stepsLabel, "steps", "Steps");
    addSlider (guidance, guidanceLabel, "guidance", "Guidance");
    addSlider (seed, seedLabel, "seed", "Seed");
    smoothingAttachment = std::make_unique<ButtonAttachment> (p.parameters(), "smoothing", smoothing);
    hostTempoAttachment = std::make_unique<ButtonAttachment> (p.parameters(), "hostTempo", hostTempo);
    hostTempo.setTooltip ("Follow the host's tempo and bars instead of the beats the model finds (for music played to the grid)");
    for (auto* c : std::initializer_list<juce::Component*> { &smoothing, &hostTempo, &modelButton, &gltfButton, &mp4Button, &beatsButton, &cancelButton, &status, &progressBar })
        addAndMakeVisible (c);
    if (standalone)
        addAndMakeVisible (openButton), addAndMakeVisible (playButton);
    modelButton.onClick = [this] { chooseModel(); };
    gltfButton.onClick = [this] { exportMotion (false); };
    mp4Button.onClick = [this] { exportMotion (true); };
    beatsButton.onClick = [this] { chooseBeatsFile(); };
    beatsButton.setTooltip ("Write the beats the model follows: a list for ictus generate --beats, Audacity labels and a MIDI tempo map");
    cancelButton.onClick = [this] { ictus.exporter().cancel(); };
    openButton.onClick = [this] { openAudio(); };
    playButton.onClick = [this] { ictus.player().isPlaying() ? ictus.player().stop() : ictus.player().play(); };
    status.setFont (juce::Font (14.0f));
    setResizable (true, true);
    setResizeLimits (360, 300, 3840, 2160);
    setSize (remembered.getWidth() >= 360 ? remembered.getWidth() : 720, remembered.getHeight() >= 300 ? remembered.getHeight() : 560);
    refresh();
    startTimerHz (60);
}

IctusEditor::~IctusEditor()
{
    stopTimer();
}

void IctusEditor::addSlider (juce::Slider& slider, juce::Label& label, const juce::String& id, const juce::String& name)
{
    slider.setSliderStyle (juce::Slider::LinearHorizontal);
    slider.setTextBoxStyle (juce::Slider::TextBoxRight, false, 50, 20);
    label.setText (name, juce::dontSendNotification);
    label.attachToComponent (&slider, true);
    addAndMakeVisible (slider);
    if (id == "steps")
        stepsAttachment = std::make_unique<SliderAttachment> (ictus.parameters(), id, slider);
    else if (id == "guidance")
        guidanceAttachment = std::make_unique<SliderAttachment> (ictus.parameters(), id, slider);
    else
        seedAttachment = std::make_unique<SliderAttachment> (ictus.parameters(), id, slider);
}

void IctusEditor::paint (juce::Graphics& g)
{
    g.fillAll (juce::Colour (0xff2b3038));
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

void IctusEditor::layOutButtons (juce::Rectangle<int>& area, const std::vector<juce::Button*>& buttons)
{
    int widest = 0;
    for (auto* b : buttons)
        widest = juce::jmax (widest, widthToFit (*b, buttonRowHeight - 4) + 4);
    const int perRow = juce::jlimit (1, int (buttons.size()), area.getWidth() / widest);
    const int width = juce::jmax (widest, juce::jmin (110, area.getWidth() / perRow));
    juce::Rectangle<int> row;
    for (size_t i = 0; i < buttons.size(); ++i)
    {
        if (i % size_t (perRow) == 0)
            row = area.removeFromTop (buttonRowHeight).withTrimmedTop (4);
        buttons[i]->setBounds (row.removeFromLeft (width).reduced (2, 0));
    }
}

void IctusEditor::resized()
{
    auto area = getLocalBounds().reduced (6);
    auto row1 = area.removeFromTop (26);
    const int third = row1.getWidth() / 3;
    steps.setBounds (row1.removeFromLeft (third).withTrimmedLeft (70));
    guidance.setBounds (row1.removeFromLeft (third).withTrimmedLeft (70));
    seed.setBounds (row1.withTrimmedLeft (50));
    std::vector<juce::Button*> buttons { &smoothing, &hostTempo, &modelButton, &gltfButton, &mp4Button, &beatsButton, &cancelButton };
    if (standalone)
        buttons.insert (buttons.end(), { &openButton, &playButton });
    layOutButtons (area, buttons);
    auto bottom = area.removeFromBottom (24);
    progressBar.setBounds (bottom.removeFromRight (juce::jmin (160, bottom.getWidth() / 3)));
    status.setBounds (bottom);
    area = area.withTrimmedTop (4).withTrimmedBottom (4);
    beatStrip.setBounds (area.removeFromBottom (juce::jmin (12, area.getHeight() / 8)));
    view.setBounds (area.withTrimmedBottom (2));
    ictus.setEditorSize (getWidth(), getHeight());
}

ViewFrame IctusEditor::currentFrame() const
{
    ViewFrame f;
    f.motion = ictus.shownMotion();
    const auto t = ictus.transport();
    const double now = juce::Time::getMillisecondCounterHiRes();
    const double ahead = t.playing ? juce::jlimit (0.0, 0.5, (now - t.stampMs) / 1000.0) : 0.0;
    const double seconds = t.seconds >= 0.0 ? t.seconds + ahead : f.motion->seconds();
    f.frame = juce::jmax (0.0, seconds * layout::motionFps);
    f.elapsed = juce::String (int (seconds) / 60) + ":" + juce::String (std::fmod (juce::jmax (0.0, seconds), 60.0), 1).paddedLeft ('0', 4);
    if (t.bpm > 0.0 && t.hasPpq)
    {
        const double beat = t.ppq + ahead * t.bpm / 60.0, secondsPerBeat = 60.0 / t.bpm;
        f.beatFlash = juce::jmax (0.0, 1.0 - (beat - std::floor (beat)) * secondsPerBeat / 0.15);
        for (double b = std::ceil (beat - 2.0 / secondsPerBeat); b <= beat + 2.0 / secondsPerBeat; b += 1.0)
        {
            f.beatOffsets.push_back ((b - beat) * secondsPerBeat);
            f.downbeats.push_back (std::fmod (b, double (juce::jmax (1, t.numerator))) == 0.0);
        }
    }
    return f;
}

juce::String IctusEditor::composeStatus() const
{
    const auto w = ictus.worker().status();
    juce::String text = juce::String (w.text) + "  |  model: " + juce::String (ictus.worker().model().id);
    if (! w.notice.empty())
        text << "  |  " << juce::String (w.notice);
    if (ictus.stateMessage().isNotEmpty())
        text << "  |  " << ictus.stateMessage();
    if (beatsMessage.isNotEmpty())
        text << "  |  " << beatsMessage;
    else if (ictus.exporter().message().isNotEmpty())
        text << "  |  " << ictus.exporter().message();
    if (ictus.droppedBlocks() > 0)
        text << "  |  " << juce::String (ictus.droppedBlocks()) << " blocks dropped";
    return text;
}

double IctusEditor::capturedSeconds() const
{
    return juce::jmax (double (ictus.timeline().end()) / CaptureTimeline::rate, ictus.worker().motion()->seconds());
}

void IctusEditor::refresh()
{
    auto frame = currentFrame();
    const auto beats = ictus.worker().followedBeats();
    beatStrip.show (beats, capturedSeconds(), frame.frame / layout::motionFps);
    view.show (std::move (frame));
    status.setText (composeStatus(), juce::dontSendNotification);
    const auto w = ictus.worker().status();
    progressValue = ictus.exporter().running() ? ictus.exporter().progress()
                                                : (w.state == WorkerStatus::State::generating ? double (w.progress) : 1.0);
    cancelButton.setEnabled (ictus.exporter().running());
    gltfButton.setEnabled (ExportJob::available() && ! ictus.exporter().running());
    mp4Button.setEnabled (ExportJob::available() && ! ictus.exporter().running());
    beatsButton.setEnabled (ExportJob::available() && beats->seconds.size() >= 2);
    playButton.setButtonText (ictus.player().isPlaying() ? "Stop" : "Play");
}

void IctusEditor::chooseModel()
{
    chooser = std::make_unique<juce::FileChooser> ("Load an Ictus checkpoint or a Diffusion-Conductor .tar", juce::File(), "*");
    chooser->launchAsync (juce::FileBrowserComponent::openMode | juce::FileBrowserComponent::canSelectFiles,
                          [this] (const juce::FileChooser& c)
                          {
                              if (c.getResult() != juce::File())
                                  ictus.loadModel (c.getResult().getFullPathName());
                          });
}

void IctusEditor::exportMotion (bool video)
{
    chooser = std::make_unique<juce::FileChooser> (video ? "Export MP4" : "Export glTF", juce::File(), video ? "*.mp4" : "*.glb;*.gltf");
    chooser->launchAsync (juce::FileBrowserComponent::saveMode | juce::FileBrowserComponent::warnAboutOverwriting,
                          [this, video] (const juce::FileChooser& c)
                          {
                              if (c.getResult() == juce::File())
                                  return;
                              beatsMessage.clear();
                              ictus.startExport (c.getResult(), video);
                          });
}

void IctusEditor::chooseBeatsFile()
{
    chooser = std::make_unique<juce::FileChooser> ("Export beats (.beats.txt, .labels.txt, .tempo.mid)", juce::File(), "*.beats.txt");
    chooser->launchAsync (juce::FileBrowserComponent::saveMode | juce::FileBrowserComponent::warnAboutOverwriting,
                          [this] (const juce::FileChooser& c)
                          {
                              if (c.getResult() != juce::File())
                                  exportBeatsTo (c.getResult());
                          });
}

void IctusEditor::exportBeatsTo (const juce::File& target)
{
    beatsMessage = ExportJob::exportBeats (target, *ictus.worker().followedBeats());
    refresh();
}

void IctusEditor::openAudio()
{
    chooser = std::make_unique<juce::FileChooser> ("Open an audio file", juce::File(), "*.wav;*.aif;*.aiff;*.flac;*.ogg");
    chooser->launchAsync (juce::FileBrowserComponent::openMode | juce::FileBrowserComponent::canSelectFiles,
                          [this] (const juce::FileChooser& c)
                          {
                              if (c.getResult() != juce::File())
                                  ictus.openAudioFile (c.getResult());
                          });
}

} // namespace ictus
