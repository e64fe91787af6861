// The editor's file handling: the file choosers (model, exports, Standalone audio) and drag and drop.

#include "PluginEditor.h"

namespace ictus
{

bool IctusEditor::isModelFile (const juce::File& file)
{
    return file.hasFileExtension ("ictus;tar;pt;pth");
}

bool IctusEditor::isAudioFile (const juce::File& file)
{
    return file.hasFileExtension ("wav;aif;aiff;flac;ogg");
}

bool IctusEditor::isInterestedInFileDrag (const juce::StringArray& files)
{
    for (const auto& name : files)
        if (isModelFile (juce::File (name)) || (standalone && isAudioFile (juce::File (name))))
            return true;
    return false;
}

void IctusEditor::filesDropped (const juce::StringArray& files, int, int)
{
    dragOver = false;
    repaint();
    for (const auto& name : files)
    {
        const juce::File file (name);
        if (isModelFile (file))
            return ictus.loadModel (file.getFullPathName());
        if (standalone && isAudioFile (file))
            return ictus.openAudioFile (file);
    }
}

void IctusEditor::fileDragEnter (const juce::StringArray&, int, int)
{
    dragOver = true;
    repaint();
}

void IctusEditor::fileDragExit (const juce::StringArray&)
{
    dragOver = false;
    repaint();
}

void IctusEditor::chooseModel()
{
    chooser = std::make_unique<juce::FileChooser> ("Load an Ictus checkpoint or a Diffusion-Conductor .tar",
                                                   juce::File(), "*");
    chooser->launchAsync (juce::FileBrowserComponent::openMode | juce::FileBrowserComponent::canSelectFiles,
                          [this] (const juce::FileChooser& c)
                          {
                              if (c.getResult() != juce::File())
                                  ictus.loadModel (c.getResult().getFullPathName());
                          });
}

void IctusEditor::exportMotion (bool video)
{
    chooser = std::make_unique<juce::FileChooser> (video ? "Export MP4" : "Export glTF", juce::File(),
                                                   video ? "*.mp4" : "*.glb;*.gltf");
    chooser->launchAsync (juce::FileBrowserComponent::saveMode | juce::FileBrowserComponent::warnAboutOverwriting,
                          [this, video] (const juce::FileChooser& c)
                          {
                              if (c.getResult() == juce::File())
                                  return;
                              editorMessage.clear();
                              ictus.startExport (c.getResult(), video);
                          });
}

void IctusEditor::chooseBeatsFile()
{
    chooser = std::make_unique<juce::FileChooser> ("Export beats (.beats.txt, .labels.txt, .tempo.mid)", juce::File(),
                                                   "*.beats.txt");
    chooser->launchAsync (juce::FileBrowserComponent::saveMode | juce::FileBrowserComponent::warnAboutOverwriting,
                          [this] (const juce::FileChooser& c)
                          {
                              if (c.getResult() != juce::File())
                                  exportBeatsTo (c.getResult());
                          });
}

void IctusEditor::openAudio()
{
    chooser =
        std::make_unique<juce::FileChooser> ("Open an audio file", juce::File(), "*.wav;*.aif;*.aiff;*.flac;*.ogg");
    chooser->launchAsync (juce::FileBrowserComponent::openMode | juce::FileBrowserComponent::canSelectFiles,
                          [this] (const juce::FileChooser& c)
                          {
                              if (c.getResult() != juce::File())
                                  ictus.openAudioFile (c.getResult());
                          });
}

} // namespace ictus
