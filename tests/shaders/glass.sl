/* glass: fresnel-weighted reflection and refraction (traced where a renderer can). */
surface glass(float Ka = .2, Kd = 0, Ks = .5, roughness = .05, eta = 1.5;
              color transmitcolor = 1; string envname = "";)
{
    normal Nf = faceforward(normalize(N), I);
    vector In = normalize(I), V = -In;
    float Kr, Kt;
    vector R, T;
    fresnel(In, Nf, In . N < 0 ? 1 / eta : eta, Kr, Kt, R, T);
    color refl = envname != "" ? color environment(envname, R) : trace(P, R);
    color refr = transmitcolor * trace(P, T);
    Oi = 1;
    Ci = Ka * ambient() + Kd * diffuse(Nf) + Ks * specular(Nf, V, roughness) + Kr * refl + Kt * refr;
}
