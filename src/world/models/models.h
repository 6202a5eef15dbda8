#pragma once
// MJCF text of the four robots, written for this project from the figures in shared FACTS.md.
// Hopper and Walker2d place their geoms in world coordinates at the reference pose (every body
// frame sits at the origin), so the numbers read like FACTS.md's "z from 1.45 to 1.05";
// HalfCheetah and Ant nest body frames at the joints.
namespace prec::world::models {

const char* hopperXml();
const char* walker2dXml();
const char* halfcheetahXml();
const char* antXml();

}  // namespace prec::world::models
