#pragma once
// What a frame shows where no surface is: the probe, nothing (alpha 0), or a colour. One
// enum for the request, the rasterised frame and the tracer.
namespace pem {

enum class Background { Probe, Transparent, Colour };

}  // namespace pem
