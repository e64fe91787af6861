// Fuzzes the model configurations a checkpoint's header carries (DiffusionModelConfig with its DenoiserConfig and
// BeatNetConfig, ContrastiveRecipe): any JSON must give a valid configuration or a clear refusal, never a JSON
// library exception.

#include "FuzzSupport.h"

#include "diffusion/DiffusionModel.h"
#include "models/BeatNet.h"
#include "models/Contrastive.h"

extern "C" int LLVMFuzzerTestOneInput (const std::uint8_t* data, std::size_t size)
{
    const auto json = nlohmann::json::parse (data, data + size, nullptr, false);
    if (json.is_discarded())
        return 0; // not JSON: the checkpoint reader refuses that before any config is read (CheckpointFuzzer)
    ictus::fuzz::expectSuccessOrRefusal ([&] { (void) ictus::DiffusionModelConfig::fromJson (json); });
    ictus::fuzz::expectSuccessOrRefusal ([&] { (void) ictus::DenoiserConfig::fromJson (json); });
    ictus::fuzz::expectSuccessOrRefusal ([&] { (void) ictus::BeatNetConfig::fromJson (json); });
    ictus::fuzz::expectSuccessOrRefusal ([&] { (void) ictus::ContrastiveRecipe::fromJson (json); });
    return 0;
}
