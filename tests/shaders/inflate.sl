/* inflate: moves every point along its normal by a constant amount. */
displacement inflate(float amount = 0.1;)
{
    P += normalize(N) * amount;
    N = calculatenormal(P);
}
