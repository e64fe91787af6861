#pragma once

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace ictus::cli
{

/** `ictus info CKPT`: prints a checkpoint's kind, config and metadata. */
void addInfoCommand (CLI::App& app);

/** `ictus strip CKPT --out CKPT`: an inference-only copy of a checkpoint (no optimizer or training state). */
void addStripCommand (CLI::App& app);

/** `ictus import FILE --out CKPT`: converts the authors' PyTorch checkpoints to Ictus checkpoints. */
void addImportCommand (CLI::App& app);

/** `ictus generate --audio FILE --model CKPT --out DIR`: conducts a piece of music. */
void addGenerateCommand (CLI::App& app);

/** `ictus render --motion FILE --out FILE...`: existing motion as video, glTF, a report page or another layout. */
void addRenderCommand (CLI::App& app);

/** `ictus beats --audio FILE --out DIR`: a recording's beats and bars as a beat list, Audacity labels and a MIDI tempo
 * map. */
void addBeatsCommand (CLI::App& app);

/** `ictus train-diffusion --data DIR --music-encoder CKPT --out CKPT`: the diffusion stage. */
void addTrainDiffusionCommand (CLI::App& app);

/** `ictus distill --model CKPT --data DIR --out CKPT`: a few-step student of a diffusion model. */
void addDistillCommand (CLI::App& app);

/** `ictus train-contrastive --data DIR --out CKPT`: the M2S-Net stage. */
void addTrainContrastiveCommand (CLI::App& app);

/** `ictus train-beats --data DIR --out CKPT`: the beat network of beat-phase models. */
void addTrainBeatsCommand (CLI::App& app);

/** `ictus attach-beats --model CKPT --beats CKPT --out CKPT`: a diffusion model finding its beats with a beat
    network. */
void addAttachBeatsCommand (CLI::App& app);

/** `ictus launch --nproc N -- train-diffusion ...`: one data-parallel training job of N local processes. */
void addLaunchCommand (CLI::App& app);

/** `ictus evaluate --data DIR --model CKPT`: the paper's metrics under the paper or corrected protocol. */
void addEvaluateCommand (CLI::App& app);

/** `ictus synth-data --out DIR --hours H --seed S`: a synthetic dataset in ConductorMotion100's layout. */
void addSynthDataCommand (CLI::App& app);

/** Warns in one line when the audio ended before the excerpt asked for (a truncated file conducts only its start). */
void warnIfAudioEndsEarly (const std::string& path, double startSeconds, double askedSeconds, double gotSeconds);

} // namespace ictus::cli
