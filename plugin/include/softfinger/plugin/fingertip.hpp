#pragma once
// The fingertip description lives in models/ (softfinger/models/fingertip.hpp), with the one
// soft-finger law that uses it; these names keep code written against the plugin working.
#include "softfinger/models/fingertip.hpp"

namespace softfinger::plugin {

using models::ContactSizeSpec;
using models::FingertipDescription;
using models::contact_size_law;
using models::unit_axis;
using models::validate;

}  // namespace softfinger::plugin
