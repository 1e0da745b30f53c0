surface crlfshader(float Kd = 1;)
{
    /* CRLF line endings and a macro split over lines */
#define SHADE(k) \
    ((k) * diffuse(faceforward(normalize(N), I)))
    Oi = Os;
    Ci = Os * Cs * SHADE(Kd);
}
