/* veil: a surface whose opacity the shader sets, not the Opacity attribute. */
surface veil(float opacity = 0.5)
{
    Oi = opacity;
    Ci = Oi * Cs;
}
