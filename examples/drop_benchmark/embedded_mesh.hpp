#pragma once
// The default scene's body, compiled into the executable (no file needed): the "spot" surface
// from assets/spot.obj (Keenan Crane, CC0; see assets/README.md).

namespace drop {
extern const char* const kEmbeddedSpotObj;
}
