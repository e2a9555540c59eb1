// Model files of an instance's exact integer program (solvers/cover_model.hpp):
// what `vpbench convert --to mps|lp` writes; any MIP solver reads them.
#pragma once
#include <string>

#include "instance/instance.hpp"

namespace vp {

enum class ModelFormat { Mps, Lp };

// Writes the model (names x<j>, y<i>, cover<i> / link<i>, coverage; i and j
// are the instance's face and view ids) atomically. InputError when rcc is
// outside (0, 1] or nothing is coverable.
void write_cover_model(const Instance& inst, double rcc, ModelFormat format, const std::string& path);

}  // namespace vp
