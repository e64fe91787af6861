#include "core/NpyTensor.h"
#include "ictus/Error.h"

#include <torch/torch.h>

namespace ictus
{

torch::Tensor toTensor (const NpyArray& array)
{
    const auto dtype = array.type() == NpyType::float32   ? torch::kFloat32
                       : array.type() == NpyType::float64 ? torch::kFloat64
                                                          : torch::kInt64;
    auto view =
        torch::from_blob (const_cast<void*> (array.data()), array.shape(), torch::TensorOptions().dtype (dtype));
    return view.clone();
}

torch::Tensor readNpyTensor (const std::string& path)
{
    return toTensor (readNpy (path));
}

void writeNpyTensor (const std::string& path, const torch::Tensor& tensor)
{
    auto t = tensor.detach().to (torch::kCPU).contiguous();
    const std::vector<int64_t> shape (t.sizes().begin(), t.sizes().end());
    if (t.scalar_type() == torch::kFloat32)
        writeNpy (path, t.data_ptr<float>(), shape);
    else if (t.scalar_type() == torch::kFloat64)
        writeNpy (path, t.data_ptr<double>(), shape);
    else if (t.scalar_type() == torch::kInt64)
        writeNpy (path, t.data_ptr<int64_t>(), shape);
    else
        throw Error (path, "cannot write tensor of this type as .npy", "float32, float64 or int64",
                     std::string (c10::toString (t.scalar_type())));
}

} // namespace ictus
