#version 450
// Clears a bucket's samples for the next bucket: every key to "no hit" and every
// fragment list to empty. A compute pass, because vkCmdFillBuffer is one thread's
// memset on lavapipe; this one runs on all of them, in the submit of the filter.
layout(local_size_x = 256) in;
layout(std430, set = 0, binding = 0) writeonly buffer Keys { uvec2 keys[]; };
layout(std430, set = 0, binding = 1) writeonly buffer Heads { uint heads[]; };
layout(push_constant) uniform Push { uint samples; } pc;

void main() {
  uint s = gl_GlobalInvocationID.x;
  if (s >= pc.samples) return;
  keys[s] = uvec2(0xffffffffu);
  heads[s] = 0xffffffffu;
}
