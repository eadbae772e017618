$CONSOLE:ONLY
' RATHOLE3D.BAS  PRINCIPAL STRESS ARC (PSA) METHOD: 3D CONE HOPPER WITH A CONICAL RAT HOLE
' AXISYMMETRIC, PER RADIAN OF AZIMUTH (CASE STUDY 6, THESIS CHAPTER 6)
' RECONSTRUCTION IN THE LAYOUT OF O'NEILL (2012) APPENDIX 11.6; NOT A COPY.
' ARCS FROM THE RAT-HOLE SURFACE (A FREE SURFACE: ARCS NORMAL TO IT, SIGMA_R' = T / K THERE)
' TO THE HOPPER WALL; EACH ARC BY NEWTON-RAPHSON ON ITS CONTACT CONDITIONS (THESIS 3.5.3).
' EXPLICIT MARCH OF PSARC.CASES.RATHOLE3D (PSARC.ANNULAR, DOCS/THEORY-INSERT.MD I-1 TO I-7):
' CELLS OF EQUAL CROSSING TIME, STEPS THAT KEEP THE JUMP FROM THE TOP CORNER ON A CELL FACE,
' UPWIND UPDATE MADE IMPLICIT IN THE OUTFLOW WHERE THE COURANT NUMBER EXCEEDS 1 (I-11).
' INPUT: THE ANSWERS FILE NAMED ON THE COMMAND LINE, ELSE THE CONSOLE (LEGACY_QB64/README.MD).
' OUTPUT: FILE OUTNAME$ IN THE FOLDER THE PROGRAM WAS STARTED FROM, OR THE SECOND ARGUMENT.
DEFDBL A-Z
ON ERROR GOTO ERRTRAP
CASENAME$ = "rathole3d": OUTNAME$ = "rathole3d.out"
PROGTITLE$ = "3D (axisymmetric) cone hopper with a conical rat hole"
F$ = " ##.##############^^^^": FI$ = " #######"
PI = 4# * ATN(1#): DEGRAD = PI / 180#
GOSUB ARGS
DIM FR(1 TO 3), FT(1 TO 3), MJ(1 TO 3, 1 TO 3), RHS(1 TO 3), SOL(1 TO 3), GA(1 TO 3, 1 TO 3), GB(1 TO 3)
GOSUB INPUTS
GOSUB MATERIAL
GOSUB GEOMETRY
GOSUB FACES
GOSUB GRID
GOSUB COEFFS
GOSUB MARCH
GOSUB RESULTS
SYSTEM

INPUTS:
PR$ = "ANGLE OF INTERNAL FRICTION PHI (DEG)? ": GOSUB ASK: PHI = VAL(A$)
PR$ = "WALL FRICTION ANGLE PHIW (DEG)? ": GOSUB ASK: PHIW = VAL(A$)
PR$ = "BULK DENSITY RHO (KG/M3)? ": GOSUB ASK: RHO = VAL(A$)
PR$ = "COHESION C (PA, ABOVE 0)? ": GOSUB ASK: COH = VAL(A$)
PR$ = "MATERIAL RATIO J (-, 0 = MOHR-COULOMB)? ": GOSUB ASK: JIN = VAL(A$)
PR$ = "GRAVITY G (M/S2)? ": GOSUB ASK: GRAV = VAL(A$)
PR$ = "HOPPER HALF-ANGLE FROM THE VERTICAL ALPHA (DEG)? ": GOSUB ASK: ALD = VAL(A$)
PR$ = "HEIGHT OF THE WALL TOP ABOVE THE APEX H (M)? ": GOSUB ASK: H = VAL(A$)
PR$ = "OUTLET RADIUS (M)? ": GOSUB ASK: BOUT = VAL(A$)
PR$ = "RAT-HOLE HALF-ANGLE FROM THE VERTICAL (DEG, 0 = FROM THE TOP DIAMETER)? ": GOSUB ASK: ARD = VAL(A$)
PR$ = "RAT-HOLE DIAMETER AT THE TOP OF THE WALL (M, USED IF THE HALF-ANGLE IS 0)? ": GOSUB ASK: DIA = VAL(A$)
PR$ = "END CUT-OFF, FRACTION OF THE WALL LENGTH ABOVE THE OUTLET EDGE (-)? ": GOSUB ASK: CUT = VAL(A$)
PR$ = "SURCHARGE OP ON THE FIRST ARC (PA)? ": GOSUB ASK: OP = VAL(A$)
PR$ = "STATE (1 = PASSIVE, 2 = ACTIVE)? ": GOSUB ASK: ST$ = A$
PR$ = "CELLS ACROSS EACH ARC N (-)? ": GOSUB ASK: NC = VAL(A$)
PR$ = "NUMBER OF MARCH STEPS M (-, 0 = AUTOMATIC)? ": GOSUB ASK: NA = VAL(A$)
ST$ = UCASE$(LTRIM$(RTRIM$(ST$)))
IF ST$ = "1" OR ST$ = "PASSIVE" THEN STATE = 1: ST$ = "passive"
IF ST$ = "2" OR ST$ = "ACTIVE" THEN STATE = 2: ST$ = "active"
IF STATE <> 2 THEN MSG$ = "state must be 2 (active) for a rat hole (passive would put the free surface in tension)": GOTO BADINPUT
IF PHI < 0 OR PHI > 89 THEN MSG$ = "phi_deg must be in [0, 89]": GOTO BADINPUT
IF PHIW < 0 OR PHIW > PHI THEN MSG$ = "phi_w_deg must be in [0, phi_deg]": GOTO BADINPUT
IF RHO <= 0 THEN MSG$ = "rho_kg_m3 must be positive": GOTO BADINPUT
IF COH <= 0 THEN MSG$ = "cohesion_Pa > 0 is required for a rat hole": GOTO BADINPUT
IF PHI = 0 THEN MSG$ = "cohesion_Pa > 0 needs phi_deg > 0": GOTO BADINPUT
IF JIN <> 0 AND JIN < 1 THEN MSG$ = "J must be 0 (Mohr-Coulomb) or at least 1": GOTO BADINPUT
IF GRAV <= 0 THEN MSG$ = "g must be positive": GOTO BADINPUT
IF ALD <= 0 OR ALD >= 90 THEN MSG$ = "alpha_deg must be in (0, 90)": GOTO BADINPUT
IF H <= 0 THEN MSG$ = "height_m must be positive": GOTO BADINPUT
IF BOUT <= 0 THEN MSG$ = "outlet_half_width_m must be positive": GOTO BADINPUT
IF ARD < 0 OR ARD >= 90 THEN MSG$ = "rathole_half_angle_deg must be 0 or in (0, 90)": GOTO BADINPUT
IF DIA < 0 THEN MSG$ = "rathole_top_diameter_m must not be negative": GOTO BADINPUT
IF (ARD = 0) = (DIA = 0) THEN MSG$ = "give exactly one of rathole_half_angle_deg and rathole_top_diameter_m": GOTO BADINPUT
IF CUT <= 0 OR CUT >= 1 THEN MSG$ = "apex_cutoff must be in (0, 1)": GOTO BADINPUT
IF OP < 0 THEN MSG$ = "surcharge_Pa must not be negative": GOTO BADINPUT
IF NC <> INT(NC) OR NC < 4 OR NC > 1000 THEN MSG$ = "n_cells must be a whole number in [4, 1000]": GOTO BADINPUT
IF NA <> INT(NA) OR NA < 0 OR NA > 1000000 THEN MSG$ = "n_arcs must be 0 (automatic) or a whole number in [1, 1000000]": GOTO BADINPUT
RETURN

MATERIAL:
IF JIN = 0 THEN SP = SIN(PHI * DEGRAD): JMAT = (1# + SP) / (1# - SP) ELSE JMAT = JIN
IF STATE = 1 THEN KR = JMAT ELSE KR = 1# / JMAT
IF COH = 0 THEN T = 0# ELSE T = COH / TAN(PHI * DEGRAD)
IF PHIW = 0 THEN
    DELTA = 0#
ELSE
    X = SIN(PHIW * DEGRAD) / SIN(PHI * DEGRAD)
    IF X >= 1# THEN DELTA = PI / 2# ELSE DELTA = ATN(X / SQR((1# - X) * (1# + X)))
END IF
PW = PHIW * DEGRAD
IF STATE = 1 THEN BETA = 0.5# * (PW + DELTA) ELSE BETA = 0.5# * (DELTA - PW)
GAM = RHO * GRAV
SIGTOP = OP + T
RETURN

GEOMETRY:
ALPH = ALD * DEGRAD
IF STATE = 1 THEN PSI = ALPH + BETA ELSE PSI = ALPH - BETA
IF PSI < 0# THEN MSG$ = "the rat-hole case needs concave-down arcs (alpha above beta_a)": GOTO BADINPUT
TW = ABS(PSI)
SA = SIN(ALPH): CA = COS(ALPH)
RTOP = H / CA: RO = BOUT / SA
IF RO >= RTOP THEN MSG$ = "outlet_half_width_m must be below the top radius": GOTO BADINPUT
REND = RO + CUT * (RTOP - RO)
IF ARD > 0 THEN
    AR = ARD * DEGRAD
ELSE
    XO = BOUT / TAN(ALPH)
    IF NOT (2# * BOUT < DIA AND DIA < 2# * H * TAN(ALPH)) THEN MSG$ = "rathole_top_diameter_m must lie between the outlet and the hopper top diameters": GOTO BADINPUT
    AR = ATN((0.5# * DIA - BOUT) / (H - XO))
END IF
IF NOT (0# < AR AND AR < ALPH) THEN MSG$ = "rat-hole half-angle must be in (0, alpha)": GOTO BADINPUT
IF TW - AR < 0.001# THEN MSG$ = "no concave-down arc from the rat hole to the wall (wall contact angle must exceed the rat-hole half-angle)": GOTO BADINPUT
' THE RAT-HOLE LINE Q0 + L D, ITS CONTACT ANGLE THC, THE WALL NORMAL N(TW)
QZ0 = BOUT: QX0 = BOUT / TAN(ALPH)
DZ0 = SIN(AR): DX0 = COS(AR): THC = AR
NWZ = SIN(TW): NWX = COS(TW)
DIM EF(0 TO NC), EC(1 TO NC), THF(0 TO NC), ZFC(0 TO NC), XFC(0 TO NC), AFC(1 TO NC), BFC(0 TO NC), SGM(1 TO NC)
RETURN

FACES:
' FACES OF EQUAL CROSSING TIME OF THE CHARACTERISTICS ON THE TOP ARC: W = R (TW - THA) COS(TH) / (-B2)
' (A / -B, THE Z OF BOTH CANCELS), ITS INTEGRAL BY 2000 TRAPEZOIDS, THE INVERSE BY LINEAR INTERPOLATION
TT = RTOP: GOSUB ARCSOLVE
DIM WCT(0 TO 2000), CCT(0 TO 2000)
FOR K = 0 TO 2000
    EK = K * (1# / 2000#): IF K = 2000 THEN EK = 1#
    TH = THA + EK * (TW - THA)
    STH = SIN(TH): CTH = COS(TH)
    THR = DTHA * (1# - EK)
    ZR = DZCA + DRA * STH + RA * CTH * THR
    XR = DXCA + DRA * CTH - RA * STH * THR
    HH = CTH * XR + STH * ZR
    MM = CTH * ZR - STH * XR
    B2 = -(HH * STH * KR + MM * CTH)
    IF NOT (B2 < 0#) THEN MSG$ = "the rat hole's characteristics must all move towards the wall on the top arc (b_hat < 0)": GOTO BADINPUT
    WCT(K) = RA * (TW - THA) * CTH / (-B2)
NEXT K
CCT(0) = 0#
FOR K = 1 TO 2000: CCT(K) = CCT(K - 1) + 0.5# * (WCT(K) + WCT(K - 1)) / 2000#: NEXT K
JJ = 0
FOR K = 0 TO NC
    XV = K * (CCT(2000) / NC)
    IF XV >= CCT(2000) THEN
        EF(K) = 1#
    ELSE
        WHILE CCT(JJ + 1) <= XV: JJ = JJ + 1: WEND
        IF CCT(JJ) = XV THEN
            EF(K) = JJ * (1# / 2000#)
        ELSE
            E0 = JJ * (1# / 2000#): E1 = (JJ + 1) * (1# / 2000#): IF JJ + 1 = 2000 THEN E1 = 1#
            SLP = (E1 - E0) / (CCT(JJ + 1) - CCT(JJ))
            EF(K) = SLP * (XV - CCT(JJ)) + E0
        END IF
    END IF
NEXT K
EF(0) = 0#: EF(NC) = 1#
FOR K = 1 TO NC: EC(K) = 0.5# * (EF(K) + EF(K - 1)): NEXT K
RETURN

ARCSOLVE:
' ARC OF MARCH LABEL TT: NEWTON-RAPHSON FOR U = (L, R, THETA_A) FROM THE CENTRED GUESS
RW = TT - 0#
UL = 0#: UR = RW: IF UR < 1D-12 THEN UR = 1D-12
UR = UR * SA / SIN(TW): UT = 0#
SCL = ABS(RW): IF ABS(TT) > SCL THEN SCL = ABS(TT)
IF SCL < 1D-300 THEN SCL = 1D-300
FOR IT = 1 TO 50
    GOSUB ARCRESID
    DETJ = MJ(1, 1) * (MJ(2, 2) * MJ(3, 3) - MJ(2, 3) * MJ(3, 2)) - MJ(1, 2) * (MJ(2, 1) * MJ(3, 3) - MJ(2, 3) * MJ(3, 1)) + MJ(1, 3) * (MJ(2, 1) * MJ(3, 2) - MJ(2, 2) * MJ(3, 1))
    X = ABS(UR): IF X < 1# THEN X = 1#
    IF ABS(DETJ) < 1D-14 * X THEN MSG$ = "no arc on the rat hole: the contact conditions are singular": GOTO BADINPUT
    FOR K3 = 1 TO 3: RHS(K3) = -FR(K3): NEXT K3
    GOSUB SOLVE3
    IF SOL(3) < -0.5# THEN SOL(3) = -0.5#
    IF SOL(3) > 0.5# THEN SOL(3) = 0.5#
    UL = UL + SOL(1): UR = UR + SOL(2): UT = UT + SOL(3)
    IF ABS(SOL(1)) + ABS(SOL(2)) <= 1D-12 * SCL AND ABS(SOL(3)) <= 1D-12 THEN EXIT FOR
NEXT IT
IF IT > 50 THEN MSG$ = "Newton-Raphson did not converge for an arc on the rat hole": GOTO BADINPUT
GOSUB ARCRESID
FOR K3 = 1 TO 3: RHS(K3) = -FT(K3): NEXT K3
GOSUB SOLVE3
IF NOT (UR > 0# AND TW - UT >= 0.001#) THEN MSG$ = "no annulus arc on the rat hole (needs R > 0 and a turning angle of 0.0573 deg)": GOTO BADINPUT
ZCA = RW * SA - UR * NWZ: XCA = RW * CA - UR * NWX
DZCA = SA - SOL(2) * NWZ: DXCA = CA - SOL(2) * NWX
RA = UR: THA = UT: DRA = SOL(2): DTHA = SOL(3)
RETURN

ARCRESID:
' CONTACT CONDITIONS FR(U), JACOBIAN MJ = DF/DU, FT = DF/DT (RAT-HOLE LINE: THETA_A = THC)
DNZ = NWZ - SIN(UT): DNX = NWX - COS(UT)
FR(1) = RW * SA - QZ0 - UL * DZ0 - UR * DNZ
FR(2) = RW * CA - QX0 - UL * DX0 - UR * DNX
FR(3) = UT - THC
MJ(1, 1) = -DZ0: MJ(1, 2) = -DNZ: MJ(1, 3) = UR * COS(UT)
MJ(2, 1) = -DX0: MJ(2, 2) = -DNX: MJ(2, 3) = -(UR * SIN(UT))
MJ(3, 1) = 0#: MJ(3, 2) = 0#: MJ(3, 3) = 1#
FT(1) = SA: FT(2) = CA: FT(3) = 0#
RETURN

SOLVE3:
' GAUSSIAN ELIMINATION WITH PARTIAL PIVOTING: MJ SOL = RHS
FOR I3 = 1 TO 3
    FOR J3 = 1 TO 3: GA(I3, J3) = MJ(I3, J3): NEXT J3
    GB(I3) = RHS(I3)
NEXT I3
FOR K3 = 1 TO 2
    P3 = K3
    FOR I3 = K3 + 1 TO 3
        IF ABS(GA(I3, K3)) > ABS(GA(P3, K3)) THEN P3 = I3
    NEXT I3
    IF P3 <> K3 THEN
        FOR J3 = 1 TO 3: SWAP GA(K3, J3), GA(P3, J3): NEXT J3
        SWAP GB(K3), GB(P3)
    END IF
    FOR I3 = K3 + 1 TO 3
        ML = GA(I3, K3) / GA(K3, K3)
        FOR J3 = K3 TO 3: GA(I3, J3) = GA(I3, J3) - ML * GA(K3, J3): NEXT J3
        GB(I3) = GB(I3) - ML * GB(K3)
    NEXT I3
NEXT K3
FOR I3 = 3 TO 1 STEP -1
    S3 = GB(I3)
    FOR J3 = I3 + 1 TO 3: S3 = S3 - GA(I3, J3) * SOL(J3): NEXT J3
    SOL(I3) = S3 / GA(I3, I3)
NEXT I3
RETURN

ARCFACES:
' ON THE ARC (ZCA, XCA, RA, THA): FACE ANGLES AND POINTS, SIDE-FLUX COEFFICIENTS BFC(),
' PROJECTED AREAS AFC(), FIRST MOMENTS SGM() OF THE CIRCULAR SEGMENTS OF THE CELLS
FOR K = 0 TO NC
    THF(K) = THA + EF(K) * (TW - THA)
    STH = SIN(THF(K)): CTH = COS(THF(K))
    ZFC(K) = ZCA + RA * STH: XFC(K) = XCA + RA * CTH
    THR = DTHA * (1# - EF(K))
    ZR = DZCA + DRA * STH + RA * CTH * THR
    XR = DXCA + DRA * CTH - RA * STH * THR
    HH = CTH * XR + STH * ZR
    MM = CTH * ZR - STH * XR
    B2 = -(HH * STH * KR + MM * CTH): BFC(K) = ZFC(K) * B2
NEXT K
FOR K = 1 TO NC
    AFC(K) = 0.5# * ZFC(K) * ZFC(K) - 0.5# * ZFC(K - 1) * ZFC(K - 1)
    DZ = ZFC(K) - ZFC(K - 1): DX = XFC(K) - XFC(K - 1)
    CH = SQR(DZ * DZ + DX * DX)
    DTH = THF(K) - THF(K - 1)
    NZ = SIN(0.5# * (THF(K) + THF(K - 1))): ZM = 0.5# * (ZFC(K) + ZFC(K - 1))
    SEGM = 0#
    IF DTH <> 0# THEN
        HALF = 0.5# * DTH: SH = SIN(HALF): RS = CH / (2# * SH): DMS = DMSIN(DTH)
        SEGA = 0.5# * RS * RS * DMS
        SOFF = RS * RS * RS * (2# / 3# * (SH * SH * SH) - COS(HALF) * 0.5# * DMS)
        SEGM = SEGA * ZM + SOFF * NZ
    END IF
    SGM(K) = SEGM
NEXT K
RETURN

GRID:
' STEPS ABOVE THE ARRIVAL: STEP I GIVES CELL I + 1, THE CELL THE JUMP FROM THE TOP CORNER CROSSES,
' THE COURANT NUMBER 1, SO THE JUMP IS ON FACE I AT ARC I AND ON THE WALL FACE AT ARC NJ = NC.
' IF THEY REACH THE LAST ARC FIRST (NO ARRIVAL, THE WALL SEES NO JUMP) NJ = 0. A GIVEN NUMBER
' OF STEPS IS CHECKED AGAINST THE MEMORY LIMIT FIRST (AND AGAIN BELOW, WITH THE AUTOMATIC ONE)
MEMB = 8# * 7# * (NA + 1#) * (NC + 1#)
IF MEMB > 1073741824# THEN MSG$ = "n_cells and n_arcs need" + STR$(INT(MEMB / 1048576#)) + " MB of arrays, above the 1024 MB this program allows": GOTO BADINPUT
DIM TJ(0 TO NC)
TJ(0) = RTOP: NJ = NC
FOR I = 0 TO NC - 1
    TT = TJ(I): GOSUB ARCSOLVE: GOSUB ARCFACES
    TJ(I + 1) = TJ(I) - AFC(I + 1) / (-BFC(I + 1))
    IF TJ(I + 1) <= REND THEN NJ = 0: EXIT FOR
NEXT I
' BELOW ARC NJ: COURANT NUMBER PER UNIT STEP ON 120 SAMPLE ARCS, GEOMETRIC TOWARDS THE OUTLET
' EDGE LABEL RO; STEPS EQUIDISTRIBUTE ITS INTEGRAL (AT MOST 0.8 EACH, AT LEAST 12 STEPS)
DIM SMP(0 TO 119), CSM(0 TO 119), CUM(0 TO 119)
DHI = TJ(NJ) - RO: DLO = REND - RO
FOR I = 0 TO 119
    TS = I * (1# / 119#): IF I = 119 THEN TS = 1#
    SMP(I) = RO + DHI * EXPD(TS * LOG(DLO / DHI))
NEXT I
FOR I = 0 TO 119
    TT = SMP(I): GOSUB ARCSOLVE: GOSUB ARCFACES
    CMAX = 0#
    FOR K = 1 TO NC
        OU = 0#: IF -BFC(K) > 0# THEN OU = -BFC(K)
        IF BFC(K - 1) > 0# THEN OU = OU + BFC(K - 1)
        NU = OU / AFC(K): IF NU > CMAX THEN CMAX = NU
    NEXT K
    CSM(I) = CMAX
NEXT I
CUM(0) = 0#
FOR I = 1 TO 119: CUM(I) = CUM(I - 1) + 0.5# * (CSM(I) + CSM(I - 1)) * (SMP(I - 1) - SMP(I)): NEXT I
NBAUTO = -INT(-(CUM(119) / 0.8#)): IF NBAUTO < 12 THEN NBAUTO = 12
NAUTO = NJ + NBAUTO
NAIN = NA: IF NA = 0 THEN NA = NAUTO
MEMB = 8# * 7# * (NA + 1#) * (NC + 1#)
IF MEMB > 1073741824# THEN MSG$ = "n_cells and n_arcs need" + STR$(INT(MEMB / 1048576#)) + " MB of arrays, above the 1024 MB this program allows": GOTO BADINPUT
NB = NA - NJ
IF NB < 1 THEN MSG$ = "n_arcs makes the explicit march unstable (it leaves no step below the arrival of the jump from the top corner); use n_arcs = 0 (automatic: about" + STR$(NAUTO) + " steps)": GOTO BADINPUT
DIM TL(0 TO NA)
FOR I = 0 TO NJ: TL(I) = TJ(I): NEXT I
STP = (CUM(119) - 0#) / NB
JJ = 0
FOR I = 0 TO NB
    XV = I * STP + 0#: IF I = NB THEN XV = CUM(119)
    IF XV >= CUM(119) THEN
        TL(NJ + I) = SMP(119)
    ELSE
        WHILE CUM(JJ + 1) <= XV: JJ = JJ + 1: WEND
        IF CUM(JJ) = XV THEN
            TL(NJ + I) = SMP(JJ)
        ELSE
            SLP = (SMP(JJ + 1) - SMP(JJ)) / (CUM(JJ + 1) - CUM(JJ))
            TL(NJ + I) = SLP * (XV - CUM(JJ)) + SMP(JJ)
        END IF
    END IF
NEXT I
TL(NJ) = TJ(NJ): TL(NA) = REND
RETURN

COEFFS:
DIM A(0 TO NA, 1 TO NC), BF(0 TO NA - 1, 0 TO NC), W(0 TO NA - 1, 1 TO NC)
DIM ZFA(0 TO NA, 0 TO NC), XFA(0 TO NA, 0 TO NC), SGA(0 TO NA, 1 TO NC)
DIM PZC(0 TO NA), PXC(0 TO NA), PRA(0 TO NA), PTHA(0 TO NA)
FOR I = 0 TO NA
    TT = TL(I): GOSUB ARCSOLVE: GOSUB ARCFACES
    PZC(I) = ZCA: PXC(I) = XCA: PRA(I) = RA: PTHA(I) = THA
    FOR K = 0 TO NC
        ZFA(I, K) = ZFC(K): XFA(I, K) = XFC(K)
        IF I < NA THEN BF(I, K) = BFC(K)
    NEXT K
    FOR K = 1 TO NC: A(I, K) = AFC(K): SGA(I, K) = SGM(K): NEXT K
NEXT I
' CELL VOLUMES PER RADIAN: QUADRILATERAL (PAPPUS) + UPPER SEGMENT - LOWER SEGMENT
FOR I = 0 TO NA - 1
    FOR K = 1 TO NC
        Z0 = ZFA(I + 1, K - 1): X0 = XFA(I + 1, K - 1): Z1 = ZFA(I + 1, K): X1 = XFA(I + 1, K)
        Z2 = ZFA(I, K): X2 = XFA(I, K): Z3 = ZFA(I, K - 1): X3 = XFA(I, K - 1)
        PM = 0#
        PM = PM + (Z0 + Z1) * (Z0 * X1 - Z1 * X0)
        PM = PM + (Z1 + Z2) * (Z1 * X2 - Z2 * X1)
        PM = PM + (Z2 + Z3) * (Z2 * X3 - Z3 * X2)
        PM = PM + (Z3 + Z0) * (Z3 * X0 - Z0 * X3)
        W(I, K) = GAM * (PM / 6# + SGA(I, K) - SGA(I + 1, K))
    NEXT K
NEXT I
' A GIVEN NUMBER OF STEPS MUST KEEP THE COURANT NUMBER AT MOST 1 BELOW THE ARRIVAL
IF NAIN > 0 THEN
    NUMAX = 0#
    FOR I = NJ TO NA - 1
        CMAX = 0#
        FOR K = 1 TO NC
            OU = 0#: IF -BF(I, K) > 0# THEN OU = -BF(I, K)
            IF BF(I, K - 1) > 0# THEN OU = OU + BF(I, K - 1)
            NU = OU / A(I, K): IF NU > CMAX THEN CMAX = NU
        NEXT K
        NU = (TL(I) - TL(I + 1)) * CMAX: IF NU > NUMAX THEN NUMAX = NU
    NEXT I
    IF NUMAX > 1# + 1D-12 THEN MSG$ = "n_arcs makes the explicit march unstable (largest Courant number above 1); use n_arcs = 0 (automatic: about" + STR$(NAUTO) + " steps)": GOTO BADINPUT
END IF
RETURN

MARCH:
' SWEEP FROM THE FREE SURFACE TO THE WALL (ALL B <= 0): PHF(K) THE FORCE THROUGH FACE K OVER THE
' STEP; OUTFLOW DK = DR (-B) OF CELL K, FROM THE OLD STRESS UP TO THE CELL'S CONTENT A, THE REST
' (COURANT NUMBER DK / A ABOVE 1) FROM THE NEW STRESS: EXPLICIT UPWIND WHERE DK <= A
DIM SIG(0 TO NA, 1 TO NC), PHF(0 TO NC), WFLX(0 TO NA - 1)
FOR K = 1 TO NC: SIG(0, K) = SIGTOP: NEXT K
SB0 = T / KR
FOR I = 0 TO NA - 1
    FOR K = 0 TO NC
        IF BF(I, K) > 0# THEN MSG$ = "the march needs every face to carry flux towards the wall (B <= 0)": GOTO BADINPUT
    NEXT K
NEXT I
NUMAX = 0#
FOR I = 0 TO NA - 1
    DR = TL(I) - TL(I + 1)
    PHF(0) = DR * (-BF(I, 0)) * SB0
    FOR K = 1 TO NC
        DK = DR * (-BF(I, K)): AK = A(I, K)
        KEEP = AK - DK: IF KEEP < 0# THEN KEEP = 0#
        OUTK = DK: IF AK < DK THEN OUTK = AK
        IMPK = DK - AK: IF IMPK < 0# THEN IMPK = 0#
        SIG(I + 1, K) = (KEEP * SIG(I, K) + W(I, K) + PHF(K - 1)) / (A(I + 1, K) + IMPK)
        PHF(K) = OUTK * SIG(I, K) + IMPK * SIG(I + 1, K)
        NU = DK / AK: IF NU > NUMAX THEN NUMAX = NU
    NEXT K
    WFLX(I) = -PHF(NC)
NEXT I
RETURN

RESULTS:
OPEN OUTPATH$ FOR OUTPUT AS #1
PRINT #1, "# psarc legacy QB64 program "; CASENAME$; ".bas: "; PROGTITLE$; ", explicit PSA march"
PRINT #1, "# input phi_deg"; : PRINT #1, USING F$; PHI
PRINT #1, "# input phi_w_deg"; : PRINT #1, USING F$; PHIW
PRINT #1, "# input rho_kg_m3"; : PRINT #1, USING F$; RHO
PRINT #1, "# input cohesion_Pa"; : PRINT #1, USING F$; COH
PRINT #1, "# input J"; : PRINT #1, USING F$; JIN
PRINT #1, "# input g"; : PRINT #1, USING F$; GRAV
PRINT #1, "# input alpha_deg"; : PRINT #1, USING F$; ALD
PRINT #1, "# input height_m"; : PRINT #1, USING F$; H
PRINT #1, "# input outlet_half_width_m"; : PRINT #1, USING F$; BOUT
PRINT #1, "# input rathole_half_angle_deg"; : PRINT #1, USING F$; ARD
PRINT #1, "# input rathole_top_diameter_m"; : PRINT #1, USING F$; DIA
PRINT #1, "# input apex_cutoff"; : PRINT #1, USING F$; CUT
PRINT #1, "# input surcharge_Pa"; : PRINT #1, USING F$; OP
PRINT #1, "# input state "; ST$
PRINT #1, "# input n_cells"; : PRINT #1, USING FI$; NC
PRINT #1, "# input n_arcs"; : PRINT #1, USING FI$; NAIN
PRINT #1, "# derived J"; : PRINT #1, USING F$; JMAT
PRINT #1, "# derived beta_rad"; : PRINT #1, USING F$; BETA
PRINT #1, "# derived T_Pa"; : PRINT #1, USING F$; T
PRINT #1, "# derived rathole_half_angle_rad"; : PRINT #1, USING F$; AR
PRINT #1, "# derived n_arcs"; : PRINT #1, USING FI$; NA
PRINT #1, "# derived max_courant"; : PRINT #1, USING F$; NUMAX
PRINT #1, "# table wall"
PRINT #1, "# columns arc r_m t_m x_m z_m sigma_R_Pa sigma_theta_Pa sigma_w_Pa tau_w_Pa sigma_R_axis_Pa vertical_force_N"
CB = COS(BETA): SB = SIN(BETA)
VF = 2# * PI
FOR I = 0 TO NA
    SRW = SIG(I, NC): STW = KR * SIG(I, NC)
    SWE = STW * CB * CB + SRW * SB * SB
    TAUW = ABS(STW - SRW) * SB * CB
    FS = 0#
    FOR K = 1 TO NC: FS = FS + A(I, K) * SIG(I, K): NEXT K
    RW = TL(I) - 0#
    PRINT #1, USING FI$; I;
    PRINT #1, USING F$; RW; TL(I); RW * CA; RW * SA; SRW - T; STW - T; SWE - T; TAUW; SIG(I, 1) - T; VF * FS
NEXT I
PRINT #1, "# table field"
PRINT #1, "# columns arc cell r_m t_m eta theta_rad z_m x_m sigma_R_Pa sigma_theta_Pa"
FOR I = 0 TO NA
    FOR K = 1 TO NC
        TH = PTHA(I) + EC(K) * (TW - PTHA(I))
        ZC = PZC(I) + PRA(I) * SIN(TH): XC = PXC(I) + PRA(I) * COS(TH)
        PRINT #1, USING FI$; I; K - 1;
        PRINT #1, USING F$; TL(I) - 0#; TL(I); EC(K); TH; ZC; XC; SIG(I, K) - T; KR * SIG(I, K) - T
    NEXT K
NEXT I
CLOSE #1
RETURN

ARGS:
' COMMAND LINE: [ANSWERS FILE [OUTPUT FILE]]. QB64 STARTS IN THE EXECUTABLE'S FOLDER, SO A
' RELATIVE NAME IS TAKEN FROM THE FOLDER THE PROGRAM WAS STARTED IN (_STARTDIR$)
ANSNAME$ = COMMAND$(1): OUTPATH$ = COMMAND$(2)
IF OUTPATH$ = "" THEN OUTPATH$ = OUTNAME$
PN$ = OUTPATH$: GOSUB FULLPATH: OUTPATH$ = PN$
IF ANSNAME$ <> "" THEN
    PN$ = ANSNAME$: GOSUB FULLPATH
    IF NOT _FILEEXISTS(PN$) THEN MSG$ = "cannot open the answers file " + ANSNAME$: GOTO BADANSWERS
    OPEN PN$ FOR INPUT AS #2: ANSFILE = 1
END IF
RETURN

FULLPATH:
' PN$ FROM THE START FOLDER UNLESS IT IS ABSOLUTE (/..., \... OR A DRIVE LETTER)
IF LEFT$(PN$, 1) <> "/" AND LEFT$(PN$, 1) <> "\" AND MID$(PN$, 2, 1) <> ":" THEN PN$ = _STARTDIR$ + PN$
RETURN

ASK:
' ONE ANSWER INTO A$: THE NEXT LINE OF THE ANSWERS FILE (LF OR CRLF), ELSE A CONSOLE LINE
NQ = NQ + 1
IF ANSFILE = 0 THEN PRINT PR$; : LINE INPUT A$: RETURN
IF EOF(2) THEN MSG$ = "the answers file ends before answer" + STR$(NQ) + " (" + RTRIM$(PR$) + ")": GOTO BADANSWERS
LINE INPUT #2, A$
RETURN

BADINPUT:
PRINT "INPUT ERROR: "; MSG$
SYSTEM 2

BADANSWERS:
PRINT "ANSWERS ERROR: "; MSG$
SYSTEM 1

ERRTRAP:
PRINT "QB64 ERROR"; ERR; "AT LINE"; _ERRORLINE
SYSTEM 1

FUNCTION DMSIN# (D AS DOUBLE)
' D - SIN(D) WITHOUT CANCELLATION: TAYLOR SERIES FOR ABS(D) < 0.5
DIM TERM AS DOUBLE, ACC AS DOUBLE, N AS DOUBLE
IF ABS(D) < 0.5# THEN
    TERM = D * D * D / 6#: ACC = TERM
    FOR N = 1 TO 11
        TERM = -TERM * D * D / ((2 * N + 2) * (2 * N + 3))
        ACC = ACC + TERM
    NEXT N
    DMSIN# = ACC
ELSE
    DMSIN# = D - SIN(D)
END IF
END FUNCTION

FUNCTION EXPD# (X AS DOUBLE)
' EXP(X) IN DOUBLE ARITHMETIC (QB64'S EXP AND ^ RETURN 80-BIT LONG DOUBLES): X = K LN2 + R,
' ABS(R) <= LN2 / 2, EXP(R) BY ITS TAYLOR POLYNOMIAL OF DEGREE 17 (HORNER), TIMES 2^K
DIM L2 AS DOUBLE, L2H AS DOUBLE, L2L AS DOUBLE, KX AS DOUBLE, RX AS DOUBLE, PX AS DOUBLE, NX AS DOUBLE
L2 = LOG(2#): L2H = INT(L2 * 1048576#) / 1048576#: L2L = L2 - L2H
KX = INT(X / L2 + 0.5#)
RX = (X - KX * L2H) - KX * L2L
PX = 1#
FOR NX = 17 TO 1 STEP -1: PX = 1# + PX * RX / NX: NEXT NX
FOR NX = 1 TO KX: PX = PX * 2#: NEXT NX
FOR NX = 1 TO -KX: PX = PX * 0.5#: NEXT NX
EXPD# = PX
END FUNCTION
