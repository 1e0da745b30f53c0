/* primvar_probe: shows the primitive variables a shader can be given, for the
 * renderer's tests: Ci = gain * foo * tint, opaque. */
surface primvar_probe(varying float foo = 0.5; uniform float gain = 1;
                      varying color tint = 1;)
{
    Oi = 1;
    Ci = gain * foo * tint;
}
