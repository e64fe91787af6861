#include "training/TrainingState.h"
#include "ictus/Error.h"
#include "models/ConfigJson.h"

#include <sstream>

namespace ictus::cli
{

namespace
{
std::string tensorsBlob (const NamedTensors& tensors)
{
    torch::serialize::OutputArchive archive;
    for (const auto& [name, tensor] : tensors)
        archive.write (name, tensor);
    return archiveToBlob (archive);
}

NamedTensors tensorsFromBlob (const std::string& blob, const std::vector<std::string>& names)
{
    torch::serialize::InputArchive archive;
    blobToArchive (blob, archive);
    NamedTensors tensors;
    for (const auto& name : names)
    {
        torch::Tensor t;
        archive.read (name, t);
        tensors.emplace_back (name, t);
    }
    return tensors;
}
} // namespace

void storeTrainingState (Checkpoint& checkpoint, const TrainingState& state)
{
    nlohmann::json training = { { "step", state.step },
                                { "loader", state.loader.toString() },
                                { "recipe", state.recipe } };
    std::vector<std::string> rawNames;
    for (const auto& entry : state.rawWeights)
        rawNames.push_back (entry.first);
    training["raw_weights"] = rawNames;
    checkpoint.setBlob ("training", training.dump());
    checkpoint.setBlob ("optimizer", state.optimizer);
    checkpoint.setBlob ("rng", tensorsBlob ({ { "state", state.rngState } }));
    if (! state.rawWeights.empty())
        checkpoint.setBlob ("raw-weights", tensorsBlob (state.rawWeights));
}

TrainingState readTrainingState (const Checkpoint& checkpoint)
{
    if (! checkpoint.hasBlob ("training") || ! checkpoint.hasBlob ("optimizer") || ! checkpoint.hasBlob ("rng"))
        throw Error (checkpoint.path, "cannot resume from this checkpoint", "a checkpoint written during training",
                     "no training state");
    const auto training = nlohmann::json::parse (checkpoint.blob ("training"));
    TrainingState state;
    state.step = wholeNumber<int64_t> (training.at ("step"), checkpoint.path + ": the training step");
    state.loader = LoaderPosition::fromString (training.at ("loader").get<std::string>());
    state.recipe = training.at ("recipe");
    state.optimizer = checkpoint.blob ("optimizer");
    state.rngState = tensorsFromBlob (checkpoint.blob ("rng"), { "state" })[0].second;
    const auto rawNames = training.value ("raw_weights", std::vector<std::string> {});
    if (! rawNames.empty())
        state.rawWeights = tensorsFromBlob (checkpoint.blob ("raw-weights"), rawNames);
    return state;
}

std::string optimizerBlob (torch::optim::Optimizer& optimizer)
{
    torch::serialize::OutputArchive archive;
    optimizer.save (archive);
    return archiveToBlob (archive);
}

void restoreOptimizer (torch::optim::Optimizer& optimizer, const std::string& blob)
{
    torch::serialize::InputArchive archive;
    blobToArchive (blob, archive);
    optimizer.load (archive);
}

WeightAverage::WeightAverage (const std::vector<torch::Tensor>& params, double decayIn)
    : parameters (params), decay (decayIn)
{
    if (enabled())
        for (const auto& p : parameters)
            averaged.push_back (p.detach().clone());
}

void WeightAverage::update()
{
    if (! enabled())
        return;
    torch::NoGradGuard noGrad;
    for (std::size_t i = 0; i < parameters.size(); ++i)
        averaged[i].mul_ (decay).add_ (parameters[i].detach(), 1.0 - decay);
}

void WeightAverage::swap()
{
    if (! enabled())
        return;
    torch::NoGradGuard noGrad;
    for (std::size_t i = 0; i < parameters.size(); ++i)
    {
        auto held = parameters[i].detach().clone();
        parameters[i].detach().copy_ (averaged[i]);
        averaged[i] = held;
    }
}

void WeightAverage::setValues (const std::vector<torch::Tensor>& values)
{
    check (values.size() == averaged.size(), "resume: the averaged weights do not match the model");
    for (std::size_t i = 0; i < values.size(); ++i)
        averaged[i].copy_ (values[i]);
}

} // namespace ictus::cli
