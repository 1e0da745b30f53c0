/* ambientlight: light from no direction, seen by ambient() (RI spec 3.2, appendix A). */
light ambientlight(float intensity = 1; color lightcolor = 1;)
{
    Cl = intensity * lightcolor;
}
