/* shinymetal2: metal that reflects an environment map. */
surface shinymetal2(float Ka = 1, Ks = 1, Kr = 1, roughness = .1; string texturename = "";)
{
    normal Nf = faceforward(normalize(N), I);
    vector V = normalize(-I);
    vector D = reflect(I, normalize(Nf));
    D = vtransform("world", D);
    color env = texturename != "" ? color environment(texturename, D) : color(0);
    Oi = Os;
    Ci = Os * Cs * (Ka * ambient() + Ks * specular(Nf, V, roughness) + Kr * env);
}
