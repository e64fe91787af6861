// Writes the seed files of tests/fuzz/corpus that need Ictus's own writers: .npy arrays, Ictus checkpoints (raw
// and in CheckpointFuzzer's header + data form), model configs, PyTorch zip archives shaped like the authors' files
// (torch::pickle_save writes torch.save's format), plugin states and capture caches. Run from the sanitized build:
//   build/sanitize/tests/fuzz/fuzz_make_seeds tests/fuzz/corpus
// The beat lists and audio seeds are made by make-seeds.sh (text by hand, audio by the ffmpeg command).

#include "CaptureTimeline.h"
#include "PluginState.h"
#include "core/Npy.h"
#include "diffusion/DiffusionModel.h"
#include "models/BeatNet.h"
#include "models/Checkpoint.h"
#include "models/Contrastive.h"

#include <torch/csrc/jit/serialization/pickle.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

namespace
{

std::string root;

void writeBytes (const std::string& name, const std::string& bytes)
{
    const auto path = root + "/" + name;
    std::filesystem::create_directories (std::filesystem::path (path).parent_path());
    std::ofstream (path, std::ios::binary) << bytes;
    std::printf ("%8zu  %s\n", bytes.size(), name.c_str());
}

std::string readBytes (const std::string& path)
{
    std::ifstream in (path, std::ios::binary);
    return { std::istreambuf_iterator<char> (in), {} };
}

void npySeeds()
{
    const float f[6] = { 0.0f, 1.0f, -2.5f, 3.25f, 1e-3f, 7.0f };
    const double d[4] = { 0.5, 1.0, 1.5, 2.0 };
    const int64_t i[3] = { 1, 2, 3 };
    const auto temp = root + "/.seed.npy";
    ictus::writeNpy (temp, f, { 2, 3 });
    writeBytes ("npy/float32-2x3.npy", readBytes (temp));
    ictus::writeNpy (temp, d, { 4 });
    writeBytes ("npy/float64-4.npy", readBytes (temp));
    ictus::writeNpy (temp, i, { 3, 1 });
    writeBytes ("npy/int64-3x1.npy", readBytes (temp));
    ictus::writeNpy (temp, f, {});
    writeBytes ("npy/float32-scalar.npy", readBytes (temp));
    std::remove (temp.c_str());
}

/** A small Ictus checkpoint of any kind: its file, and the header JSON + NUL + data form CheckpointFuzzer rehashes. */
void checkpointSeeds (const std::string& name, ictus::Checkpoint c)
{
    const auto temp = root + "/.seed.ictus";
    ictus::saveCheckpoint (temp, c);
    const auto file = readBytes (temp);
    std::remove (temp.c_str());
    writeBytes ("checkpoint/" + name + ".ictus", file);
    const auto headerBytes = std::size_t (std::uint8_t (file[12])) | std::size_t (std::uint8_t (file[13])) << 8;
    writeBytes ("checkpoint/" + name + ".body", std::string (1, '\1') + file.substr (20, headerBytes)
                                                    + std::string (1, '\0') + file.substr (20 + headerBytes));
}

void checkpointSeeds()
{
    torch::nn::Linear small (2, 3);
    checkpointSeeds ("linear", ictus::makeCheckpoint ("test", *small, { { "in", 2 } }));
    ictus::DiffusionModelConfig config;
    config.denoiser.layers = 1;
    config.denoiser.latent = 16;
    config.denoiser.ffn = 8;
    config.denoiser.heads = 2;
    config.denoiser.numFrames = 8;
    config.trainedFrames = 8;
    ictus::Checkpoint c;
    c.kind = "diffusion-conductor";
    c.config = config.toJson();
    c.metadata = ictus::standardMetadata();
    c.tensors.emplace_back ("denoiser.sequence_embedding", torch::zeros ({ 8, 16 }));
    checkpointSeeds ("diffusion-partial", c); // config and header reach the model; its tensors are missing
}

void configSeeds()
{
    ictus::DiffusionModelConfig config;
    writeBytes ("model_config/diffusion-default.json", config.toJson().dump());
    config.beatPhase = config.barPhase = true;
    config.denoiser.musicFeats = config.conditionWidth();
    config.beatNet = ictus::BeatNetConfig();
    writeBytes ("model_config/diffusion-beats.json", config.toJson().dump());
    config.distilled = ictus::DistilledSampling { { 999, 749, 499, 249 }, 2.0f, "default.ictus", "1ae0c866" };
    writeBytes ("model_config/diffusion-distilled.json", config.toJson().dump());
    config.denoiser.splitStylization = true;
    config.beatNet->decoderPreferredBpm = 80.0;
    writeBytes ("model_config/diffusion-split.json", config.toJson().dump());
    writeBytes ("model_config/beat-net.json", ictus::BeatNetConfig().toJson().dump());
    writeBytes ("model_config/contrastive.json", ictus::ContrastiveRecipe().toJson().dump());
}

std::string pickled (const c10::IValue& value)
{
    const auto bytes = torch::pickle_save (value);
    return { bytes.begin(), bytes.end() };
}

void archiveSeeds()
{
    c10::Dict<std::string, torch::Tensor> plain;
    plain.insert ("conv.weight", torch::arange (6, torch::kFloat32).reshape ({ 2, 3 }));
    plain.insert ("conv.bias", torch::ones ({ 2 }));
    plain.insert ("bn.num_batches_tracked", torch::tensor (int64_t (7)));
    writeBytes ("torch_archive/state-dict.pt", pickled (plain));
    c10::Dict<std::string, torch::Tensor> m2snet; // the keys the importer recognises, tiny tensors
    m2snet.insert ("module.fuse_layer.0.weight", torch::ones ({ 2, 2 }));
    m2snet.insert ("module.music_encoder.conv1.0.conv2d_layer.0.weight", torch::ones ({ 1, 1, 1, 1 }));
    writeBytes ("importer/m2snet-like.pt", pickled (m2snet));
    c10::Dict<std::string, torch::Tensor> gan;
    gan.insert ("noise_BN.weight", torch::ones ({ 4 }));
    gan.insert ("tcn.TCN.tcn.tcn.network.0.conv1.weight_g", torch::ones ({ 2, 1, 1 }));
    gan.insert ("tcn.TCN.tcn.tcn.network.0.conv1.weight_v", torch::ones ({ 2, 3, 5 }));
    writeBytes ("importer/m2sgan-like.pt", pickled (gan));
    c10::impl::GenericDict trainer (c10::StringType::get(), c10::AnyType::get()); // {encoder, ep, total_it}
    trainer.insert ("encoder", plain);
    trainer.insert ("ep", int64_t (3));
    trainer.insert ("total_it", int64_t (1200));
    trainer.insert ("note", std::string ("seed"));
    writeBytes ("torch_archive/trainer-dict.pt", pickled (trainer));
    writeBytes ("checkpoint/trainer-dict.pt", pickled (trainer));
}

void pluginSeeds()
{
    ictus::PluginState s;
    s.editorWidth = 640;
    s.editorHeight = 480;
    s.modelId = "diffusion-conductor:seed";
    s.instanceId = "0f8e7d6c-5b4a-3921-8070-605040302010";
    s.motion.frames = 2;
    s.motion.xy.assign (2 * ictus::layout::joints * 2, 0.5f);
    s.beats.seconds = { 0.5, 1.0, 1.5 };
    s.beats.indexInBar = { 0, 1, 2 };
    s.beats.beatsPerBar = { 3, 3, 3 };
    s.parameters = juce::ValueTree ("Parameters");
    s.parameters.appendChild (juce::ValueTree ("PARAM", { { "id", "steps" }, { "value", 20 } }), nullptr);
    const auto block = s.write();
    const std::string bytes (static_cast<const char*> (block.getData()), block.getSize());
    writeBytes ("plugin_state/state.bin", bytes);
    writeBytes ("plugin_state/payload.bin", std::string (1, '\1') + bytes.substr (24));

    ictus::CaptureTimeline timeline;
    ictus::CaptureBlock b;
    b.position.sampleRate = 22050.0;
    b.position.hasTime = b.position.hasBpm = b.position.hasPpq = b.position.hasTimeSignature = true;
    b.position.bpm = 120.0;
    std::vector<float> samples (512, 0.25f);
    b.numSamples = int (samples.size());
    timeline.file (b, samples.data());
    const auto temp = juce::File (root + "/.seed.capture.bin");
    timeline.save (temp);
    writeBytes ("capture_cache/tempo.bin", readBytes (temp.getFullPathName().toStdString()));
    temp.deleteFile();
}

} // namespace

int main (int argc, char** argv)
{
    if (argc != 2)
    {
        std::fprintf (stderr, "usage: fuzz_make_seeds CORPUS_DIR\n");
        return 2;
    }
    root = argv[1];
    npySeeds();
    checkpointSeeds();
    configSeeds();
    archiveSeeds();
    pluginSeeds();
    return 0;
}
