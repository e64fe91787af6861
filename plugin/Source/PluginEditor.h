#pragma once

#include "ConductorView.h"
#include "EditorLayout.h"
#include "PluginProcessor.h"
#include "TimelineStrip.h"

#include <juce_audio_processors/juce_audio_processors.h>

namespace ictus
{

/** The editor: the conductor moving with the host playhead (at rest until motion exists), the timeline of the
    captured audio, the beats followed and what is generated, status, progress, the parameters, the model file,
    glTF / MP4 / beat export and drag and drop of a model (and, in the Standalone, an audio file player). */
class IctusEditor : public juce::AudioProcessorEditor, public juce::FileDragAndDropTarget, private juce::Timer
{
public:
    /** An editor for the processor, at the remembered size; the Standalone's controls when it is the Standalone. */
    explicit IctusEditor (IctusProcessor& processor);

    /** An editor with or without the Standalone's controls (audio file, Play, seeking; tests). */
    IctusEditor (IctusProcessor& processor, bool standaloneControls);

    ~IctusEditor() override;

    /** Fills the background (and outlines the editor while a usable file is dragged over it). */
    void paint (juce::Graphics& g) override;

    /** Lays the controls out in rows that give each the width it needs, then the view, the timeline and the status. */
    void resized() override;

    /** The moment the view shows now (host playhead, extrapolated while playing; the rest pose before any motion). */
    ViewFrame currentFrame() const;

    /** The status line's text now. */
    juce::String statusText() const { return status.getText(); }

    /** Whether the Guidance knob is active: the loaded model reads it. */
    bool guidanceActive() const { return guidance.isEnabled(); }

    /** Updates the view, the timeline and the status (the timer's work; public for tests). */
    void refresh();

    /** Writes the beats the motion follows beside `target` (Export beats' work once a name is chosen; public for
        tests); the outcome goes to the status line. */
    void exportBeatsTo (const juce::File& target);

    /** The width at which the button's label fits on one line at this height (JUCE's own measure for text buttons). */
    static int widthToFit (juce::Button& button, int height);

    /** Whether the files hold a model, or (Standalone) an audio file, to open. */
    bool isInterestedInFileDrag (const juce::StringArray& files) override;

    /** Opens the first dropped model (loaded on the worker) or, in the Standalone, audio file. */
    void filesDropped (const juce::StringArray& files, int x, int y) override;

    /** Outlines the editor while usable files are over it. */
    void fileDragEnter (const juce::StringArray& files, int x, int y) override;

    /** Stops outlining. */
    void fileDragExit (const juce::StringArray& files) override;

    /** The timeline strip (tests click on it). */
    TimelineStrip& timelineStrip() { return timeline; }

    /** Whether a file is a model the editor opens when dropped (.ictus, or the authors' .tar / .pt / .pth). */
    static bool isModelFile (const juce::File& file);

    /** Whether a file is audio the Standalone plays when dropped (.wav, .aif, .aiff, .flac, .ogg). */
    static bool isAudioFile (const juce::File& file);

private:
    void timerCallback() override { refresh(); }
    void addControls();
    void attachParameters();
    std::vector<juce::Button*> buttons();
    void layOutControls (juce::Rectangle<int>& area);
    void chooseModel();
    void exportMotion (bool video);
    void chooseBeatsFile();
    double playheadSeconds (double motionSeconds) const;
    TimelineState timelineState (double positionSeconds) const;
    void openAudio();
    void updateProgress (const WorkerStatus& w);
    juce::String composeStatus (const WorkerStatus& w, const ModelInfo& model) const;
    void showGuidanceFor (const ModelInfo& model);

    using SliderAttachment = juce::AudioProcessorValueTreeState::SliderAttachment;
    using ButtonAttachment = juce::AudioProcessorValueTreeState::ButtonAttachment;

    static constexpr int buttonRowHeight = 30;
    static constexpr int sliderRowHeight = 28;

    IctusProcessor& ictus;
    const bool standalone;
    ConductorView view;
    TimelineStrip timeline;
    LabelledSlider steps { "Steps" }, guidance { "Guidance" }, seed { "Seed" };
    juce::Label status;
    juce::ToggleButton smoothing { "Smoothing" }, hostTempo { "Host tempo" }, refine { "Refine" };
    juce::TextButton modelButton { "Model..." }, gltfButton { "Export glTF" }, mp4Button { "Export MP4" },
        beatsButton { "Export beats" }, cancelButton { "Cancel" }, openButton { "Open audio..." },
        playButton { "Play" };
    double progressValue = 0.0;
    juce::ProgressBar progressBar { progressValue };
    std::unique_ptr<SliderAttachment> stepsAttachment, guidanceAttachment, seedAttachment;
    std::unique_ptr<ButtonAttachment> smoothingAttachment, hostTempoAttachment, refineAttachment;
    std::unique_ptr<juce::FileChooser> chooser;
    juce::TooltipWindow tooltips { this, 600 };
    juce::String editorMessage; // the last beat export's or drop's outcome, shown until another export starts
    bool dragOver = false;

    JUCE_DECLARE_NON_COPYABLE_WITH_LEAK_DETECTOR (IctusEditor)
};

} // namespace ictus
