// `mirror_of`: a class written as another's mirror image (left and right swapped, lateral signs flipped), so
// that a behavior states each one-sided cost once.
#pragma once

#include "compiler/behavior_spec.h"
#include "compiler/diagnostics.h"

namespace hmpc {
namespace compiler {

/// Replaces every class with `mirror_of: NAME` by NAME's declaration mirrored through spec->mirror: in every
/// name (the classes it extends and mixes in, its terms, transitions and their targets, the names inside its
/// expressions) a prefix of a `swap` pair becomes the other, and a name listed in `negate` is negated after
/// the swap. Reports a class that mirrors an unknown class or another mirror, a mirror without `mirror:`,
/// and a mirrored class that declares anything but `mirror_of`, `abstract`, `entry` and `description`.
void ExpandMirrors(BehaviorSpec* spec, Diagnostics* diagnostics);

/// The mirror of one name (for tests and messages): the first `swap` pair whose either prefix starts it.
std::string MirrorName(const MirrorSpec& mirror, const std::string& name);

/// The mirror of an expression's text: each name that is not a component (`.xy`) or a function mirrored,
/// negated names written as `(-NAME)`.
std::string MirrorExpression(const MirrorSpec& mirror, const std::string& text);

}  // namespace compiler
}  // namespace hmpc
