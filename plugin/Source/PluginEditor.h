#pragma once

#include "BeatStrip.h"
#include "ConductorView.h"
#include "PluginProcessor.h"

#include <juce_audio_processors/juce_audio_processors.h>

namespace ictus
{

/** The editor: the conductor moving with the host playhead, beat markers, the strip of the beats the model
    follows, status, progress, the parameters, the model file, glTF / MP4 / beat export (and, in the Standalone,
    an audio file player). */
class IctusEditor : public juce::AudioProcessorEditor, private juce::Timer
{
public:
    /** An editor for the processor, at the remembered size. */
    explicit IctusEditor (IctusProcessor& processor);
    ~IctusEditor() override;

    void paint (juce::Graphics& g) override;
    void resized() override;

    /** The moment the view shows now (host playhead, extrapolated while playing). */
    ViewFrame currentFrame() const;

    /** The status line's text now. */
    juce::String statusText() const { return status.getText(); }

    /** Updates the view and the status (the timer's work; public for tests). */
    void refresh();

    /** Writes the beats the motion follows beside `target` (Export beats' work once a name is chosen; public for
        tests); the outcome goes to the status line. */
    void exportBeatsTo (const juce::File& target);

    /** The width at which the button's label fits on one line at this height (JUCE's own measure for text buttons). */
    static int widthToFit (juce::Button& button, int height);

private:
    void timerCallback() override { refresh(); }
    /** Places the buttons in as few rows of the area's top as keep every label on one line. */
    static void layOutButtons (juce::Rectangle<int>& area, const std::vector<juce::Button*>& buttons);
    void addSlider (juce::Slider& slider, juce::Label& label, const juce::String& id, const juce::String& name);
    void chooseModel();
    void exportMotion (bool video);
    void chooseBeatsFile();
    double capturedSeconds() const;
    void openAudio();
    juce::String composeStatus() const;

    using SliderAttachment = juce::AudioProcessorValueTreeState::SliderAttachment;
    using ButtonAttachment = juce::AudioProcessorValueTreeState::ButtonAttachment;

    static constexpr int buttonRowHeight = 30;

    IctusProcessor& ictus;
    ConductorView view;
    BeatStrip beatStrip;
    juce::Label status, stepsLabel, guidanceLabel, seedLabel;
    juce::Slider steps, guidance, seed;
    juce::ToggleButton smoothing { "Smoothing" }, hostTempo { "Host tempo" };
    juce::TextButton modelButton { "Model..." }, gltfButton { "Export glTF" }, mp4Button { "Export MP4" },
        beatsButton { "Export beats" }, cancelButton { "Cancel" }, openButton { "Open audio..." }, playButton { "Play" };
    double progressValue = 0.0;
    juce::ProgressBar progressBar { progressValue };
    std::unique_ptr<SliderAttachment> stepsAttachment, guidanceAttachment, seedAttachment;
    std::unique_ptr<ButtonAttachment> smoothingAttachment, hostTempoAttachment;
    std::unique_ptr<juce::FileChooser> chooser;
    juce::String beatsMessage; // the last beat export's outcome, shown until another export starts
    bool standalone = false;

    JUCE_DECLARE_NON_COPYABLE_WITH_LEAK_DETECTOR (IctusEditor)
};

} // namespace ictus
