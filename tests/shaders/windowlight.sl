/* windowlight: a distant light through a window frame pattern. */
light windowlight(float intensity = 1; color lightcolor = 1; float panes = 4, frame = .05;
                  point from = point "shader" (0, 0, 0), to = point "shader" (0, 0, 1);)
{
    solar(to - from, PI / 2) {
        point Pl = transform("shader", Ps);
        float x = mod(xcomp(Pl) * panes, 1), y = mod(ycomp(Pl) * panes, 1);
        float open = step(frame, x) * step(frame, y);
        Cl = intensity * lightcolor * open;
    }
}
