/* bumpy: displaces the surface along its normal by a texture map's value, scaled by
 * Km (RI spec 3.2, appendix A). slvk has no texture maps yet: with a map named,
 * texture() gives its documented fallback (0, no displacement) and a warning. */
displacement bumpy(float Km = 1; string texturename = "";)
{
    if (texturename != "") {
        float amp = Km * float texture(texturename, s, t);
        P += amp * normalize(N);
        N = calculatenormal(P);
    }
}
