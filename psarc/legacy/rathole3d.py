"""Line-for-line port of ``legacy_qb64/rathole3d.bas`` (3D cone hopper with a conical rat hole).

One function per labelled block of the program (INPUTS, MATERIAL, GEOMETRY, FACES, ARCSOLVE,
ARCRESID, SOLVE3, ARCFACES, GRID, COEFFS, MARCH, RESULTS) and per FUNCTION, with the program's variable
names, loop order and order of arithmetic. ``V`` holds the program's module-level variables (a
string ``X$`` is ``V.X_``); arrays keep the program's index ranges (cells 1..NC, faces 0..NC,
arcs 0..NA). Every block is tagged with the lines of the .bas it mirrors;
``tests/test_legacy_provenance.py`` checks the tags and that each statement quoted after
``# BAS:`` is on the lines of its block's tag.

The modern API for the same computation is ``psarc.solve("rathole3d", method="explicit")``
(psarc.cases.rathole3d, psarc.annular); the port agrees with it to round-off
(tests/test_legacy_ports.py). The one difference of method: the program solves the 3x3
Newton-Raphson systems by Gaussian elimination with partial pivoting (SOLVE3), psarc by LAPACK.
"""
from __future__ import annotations

import math
import os

from ._qbasic import (INT, STR, VAL, Answers, AnswersError, LegacyInputError, PrintFile, UCASE_TRIM, new_vars,
                      zeros, zeros2, is_absolute_name, startdir)

BAS_FILE = "rathole3d.bas"
BAS_SHA256 = "b4f8a1d38cd3ebe9f6fd3f85658565aba58462f6a602803fbdb8ab3afff677a7"

# BAS L14-L17: program constants
CASENAME = "rathole3d"
OUTNAME = "rathole3d.out"
PROGTITLE = "3D (axisymmetric) cone hopper with a conical rat hole"
F = " ##.##############^^^^"
FI = " #######"
PI = 4.0 * math.atan(1.0)
DEGRAD = PI / 180.0

PROMPT_TEXTS = (
    "ANGLE OF INTERNAL FRICTION PHI (DEG)? ",
    "WALL FRICTION ANGLE PHIW (DEG)? ",
    "BULK DENSITY RHO (KG/M3)? ",
    "COHESION C (PA, ABOVE 0)? ",
    "MATERIAL RATIO J (-, 0 = MOHR-COULOMB)? ",
    "GRAVITY G (M/S2)? ",
    "HOPPER HALF-ANGLE FROM THE VERTICAL ALPHA (DEG)? ",
    "HEIGHT OF THE WALL TOP ABOVE THE APEX H (M)? ",
    "OUTLET RADIUS (M)? ",
    "RAT-HOLE HALF-ANGLE FROM THE VERTICAL (DEG, 0 = FROM THE TOP DIAMETER)? ",
    "RAT-HOLE DIAMETER AT THE TOP OF THE WALL (M, USED IF THE HALF-ANGLE IS 0)? ",
    "END CUT-OFF, FRACTION OF THE WALL LENGTH ABOVE THE OUTLET EDGE (-)? ",
    "SURCHARGE OP ON THE FIRST ARC (PA)? ",
    "STATE (1 = PASSIVE, 2 = ACTIVE)? ",
    "CELLS ACROSS EACH ARC N (-)? ",
    "NUMBER OF MARCH STEPS M (-, 0 = AUTOMATIC)? ",
)


def ARGS(V, ANSNAME="", OUTPATH=""):
    # BAS L436-L447 (ARGS): the command line [answers file [output file]]
    # BAS: ANSNAME$ = COMMAND$(1): OUTPATH$ = COMMAND$(2)
    V.ANSNAME_, V.OUTPATH_, V.ANSFILE = ANSNAME, OUTPATH, 0
    # BAS: IF OUTPATH$ = "" THEN OUTPATH$ = OUTNAME$
    if V.OUTPATH_ == "":
        V.OUTPATH_ = OUTNAME
    V.PN_ = V.OUTPATH_
    FULLPATH(V)
    V.OUTPATH_ = V.PN_
    if V.ANSNAME_ != "":
        V.PN_ = V.ANSNAME_
        FULLPATH(V)
        # BAS: IF NOT _FILEEXISTS(PN$) THEN MSG$ = "cannot open the answers file " + ANSNAME$: GOTO BADANSWERS
        if not os.path.isfile(V.PN_):
            BADANSWERS("cannot open the answers file " + V.ANSNAME_)
        # BAS: OPEN PN$ FOR INPUT AS #2: ANSFILE = 1
        V.ANSFILE = 1


def FULLPATH(V):
    # BAS L449-L452 (FULLPATH): a relative name from _STARTDIR$ (QB64 runs in the exe's folder)
    if not is_absolute_name(V.PN_):
        V.PN_ = startdir() + V.PN_


def ASK(V, ANS, PR):
    # BAS L454-L460 (ASK): the next answer, after an EOF check
    # BAS: NQ = NQ + 1
    V.NQ = V.NQ + 1
    if ANS.console:
        print(PR, end="", flush=True)
    # BAS: IF EOF(2) THEN MSG$ = "the answers file ends before answer" + STR$(NQ) + " (" + RTRIM$(PR$) + ")": GOTO BADANSWERS
    if ANS.eof():
        BADANSWERS("the answers file ends before answer" + STR(V.NQ) + " (" + PR.rstrip(" ") + ")")
    # BAS: LINE INPUT #2, A$
    return ANS.line_input(PR)


def BADANSWERS(MSG):
    # BAS L466-L468 (BADANSWERS): PRINT "ANSWERS ERROR: "; MSG$: SYSTEM 1
    raise AnswersError("ANSWERS ERROR: " + MSG)


def BADINPUT(MSG):
    # BAS L462-L464 (BADINPUT): PRINT "INPUT ERROR: "; MSG$: SYSTEM 2
    raise LegacyInputError("INPUT ERROR: " + MSG)



def DMSIN(D):
    # BAS L474-L487 (FUNCTION DMSIN): D - SIN(D) without cancellation
    if abs(D) < 0.5:
        # BAS: TERM = D * D * D / 6#: ACC = TERM
        TERM = D * D * D / 6.0
        ACC = TERM
        for N in range(1, 12):
            # BAS: TERM = -TERM * D * D / ((2 * N + 2) * (2 * N + 3))
            TERM = -TERM * D * D / ((2.0 * N + 2.0) * (2.0 * N + 3.0))
            ACC = ACC + TERM
        return ACC
    # BAS: DMSIN# = D - SIN(D)
    return D - math.sin(D)



def EXPD(X):
    # BAS L489-L501 (FUNCTION EXPD): EXP(X) in double arithmetic (QB64's EXP and ^ are long double)
    # BAS: L2 = LOG(2#): L2H = INT(L2 * 1048576#) / 1048576#: L2L = L2 - L2H
    L2 = math.log(2.0)
    L2H = INT(L2 * 1048576.0) / 1048576.0
    L2L = L2 - L2H
    # BAS: KX = INT(X / L2 + 0.5#)
    KX = INT(X / L2 + 0.5)
    # BAS: RX = (X - KX * L2H) - KX * L2L
    RX = (X - KX * L2H) - KX * L2L
    PX = 1.0
    for NX in range(17, 0, -1):
        # BAS: FOR NX = 17 TO 1 STEP -1: PX = 1# + PX * RX / NX: NEXT NX
        PX = 1.0 + PX * RX / float(NX)
    for NX in range(1, int(KX) + 1):
        # BAS: FOR NX = 1 TO KX: PX = PX * 2#: NEXT NX
        PX = PX * 2.0
    for NX in range(1, int(-KX) + 1):
        # BAS: FOR NX = 1 TO -KX: PX = PX * 0.5#: NEXT NX
        PX = PX * 0.5
    return PX


def INPUTS(V, ANS):
    # BAS L30-L68 (INPUTS)
    # BAS L31-L46: the prompts, answers through VAL
    V.PHI = VAL(ASK(V, ANS, PROMPT_TEXTS[0]))
    V.PHIW = VAL(ASK(V, ANS, PROMPT_TEXTS[1]))
    V.RHO = VAL(ASK(V, ANS, PROMPT_TEXTS[2]))
    V.COH = VAL(ASK(V, ANS, PROMPT_TEXTS[3]))
    V.JIN = VAL(ASK(V, ANS, PROMPT_TEXTS[4]))
    V.GRAV = VAL(ASK(V, ANS, PROMPT_TEXTS[5]))
    V.ALD = VAL(ASK(V, ANS, PROMPT_TEXTS[6]))
    V.H = VAL(ASK(V, ANS, PROMPT_TEXTS[7]))
    V.BOUT = VAL(ASK(V, ANS, PROMPT_TEXTS[8]))
    V.ARD = VAL(ASK(V, ANS, PROMPT_TEXTS[9]))
    V.DIA = VAL(ASK(V, ANS, PROMPT_TEXTS[10]))
    V.CUT = VAL(ASK(V, ANS, PROMPT_TEXTS[11]))
    V.OP = VAL(ASK(V, ANS, PROMPT_TEXTS[12]))
    V.ST_ = ASK(V, ANS, PROMPT_TEXTS[13])
    V.NC = VAL(ASK(V, ANS, PROMPT_TEXTS[14]))
    V.NA = VAL(ASK(V, ANS, PROMPT_TEXTS[15]))
    # BAS L47-L50: the state, by number or word
    V.ST_ = UCASE_TRIM(V.ST_)
    V.STATE = 0
    if V.ST_ == "1" or V.ST_ == "PASSIVE":
        V.STATE, V.ST_ = 1, "passive"
    if V.ST_ == "2" or V.ST_ == "ACTIVE":
        V.STATE, V.ST_ = 2, "active"
    # BAS: IF STATE <> 2 THEN MSG$ = "state must be 2 (active) for a rat hole (passive would put the free surface in tension)": GOTO BADINPUT
    if V.STATE != 2:
        BADINPUT("state must be 2 (active) for a rat hole (passive would put the free surface in tension)")
    # BAS L51-L67: range checks (psarc.params and psarc.cases.rathole3d rules)
    if V.PHI < 0 or V.PHI > 89:
        BADINPUT("phi_deg must be in [0, 89]")
    if V.PHIW < 0 or V.PHIW > V.PHI:
        BADINPUT("phi_w_deg must be in [0, phi_deg]")
    if V.RHO <= 0:
        BADINPUT("rho_kg_m3 must be positive")
    if V.COH <= 0:
        BADINPUT("cohesion_Pa > 0 is required for a rat hole")
    if V.PHI == 0:
        BADINPUT("cohesion_Pa > 0 needs phi_deg > 0")
    if V.JIN != 0 and V.JIN < 1:
        BADINPUT("J must be 0 (Mohr-Coulomb) or at least 1")
    if V.GRAV <= 0:
        BADINPUT("g must be positive")
    if V.ALD <= 0 or V.ALD >= 90:
        BADINPUT("alpha_deg must be in (0, 90)")
    if V.H <= 0:
        BADINPUT("height_m must be positive")
    if V.BOUT <= 0:
        BADINPUT("outlet_half_width_m must be positive")
    if V.ARD < 0 or V.ARD >= 90:
        BADINPUT("rathole_half_angle_deg must be 0 or in (0, 90)")
    if V.DIA < 0:
        BADINPUT("rathole_top_diameter_m must not be negative")
    # BAS: IF (ARD = 0) = (DIA = 0) THEN
    if (V.ARD == 0) == (V.DIA == 0):
        BADINPUT("give exactly one of rathole_half_angle_deg and rathole_top_diameter_m")
    if V.CUT <= 0 or V.CUT >= 1:
        BADINPUT("apex_cutoff must be in (0, 1)")
    if V.OP < 0:
        BADINPUT("surcharge_Pa must not be negative")
    if V.NC != INT(V.NC) or V.NC < 4 or V.NC > 1000:
        BADINPUT("n_cells must be a whole number in [4, 1000]")
    if V.NA != INT(V.NA) or V.NA < 0 or V.NA > 1000000:
        BADINPUT("n_arcs must be 0 (automatic) or a whole number in [1, 1000000]")
    V.NC, V.NA = int(V.NC), int(V.NA)


def MATERIAL(V):
    # BAS L70-L84 (MATERIAL)
    # BAS: IF JIN = 0 THEN SP = SIN(PHI * DEGRAD): JMAT = (1# + SP) / (1# - SP) ELSE JMAT = JIN
    if V.JIN == 0:
        V.SP = math.sin(V.PHI * DEGRAD)
        V.JMAT = (1.0 + V.SP) / (1.0 - V.SP)
    else:
        V.JMAT = V.JIN
    # BAS: IF STATE = 1 THEN KR = JMAT ELSE KR = 1# / JMAT
    V.KR = V.JMAT if V.STATE == 1 else 1.0 / V.JMAT
    # BAS: IF COH = 0 THEN T = 0# ELSE T = COH / TAN(PHI * DEGRAD)
    V.T = 0.0 if V.COH == 0 else V.COH / math.tan(V.PHI * DEGRAD)
    # BAS L74-L79: DELTA = ASIN(SIN(PHIW) / SIN(PHI)) through ATN
    if V.PHIW == 0:
        V.DELTA = 0.0
    else:
        V.X = math.sin(V.PHIW * DEGRAD) / math.sin(V.PHI * DEGRAD)
        # BAS: IF X >= 1# THEN DELTA = PI / 2# ELSE DELTA = ATN(X / SQR((1# - X) * (1# + X)))
        if V.X >= 1.0:
            V.DELTA = PI / 2.0
        else:
            V.DELTA = math.atan(V.X / math.sqrt((1.0 - V.X) * (1.0 + V.X)))
    # BAS L80-L83
    V.PW = V.PHIW * DEGRAD
    # BAS: IF STATE = 1 THEN BETA = 0.5# * (PW + DELTA) ELSE BETA = 0.5# * (DELTA - PW)
    V.BETA = 0.5 * (V.PW + V.DELTA) if V.STATE == 1 else 0.5 * (V.DELTA - V.PW)
    V.GAM = V.RHO * V.GRAV
    V.SIGTOP = V.OP + V.T



def GEOMETRY(V):
    # BAS L86-L109 (GEOMETRY)
    # BAS L87-L90: turning angle PSI (concave-down arcs only), wall angle TW
    V.ALPH = V.ALD * DEGRAD
    V.PSI = V.ALPH + V.BETA if V.STATE == 1 else V.ALPH - V.BETA
    if V.PSI < 0.0:
        BADINPUT("the rat-hole case needs concave-down arcs (alpha above beta_a)")
    V.TW = abs(V.PSI)
    # BAS L91-L95: top arc, outlet-edge label RO, end arc
    V.SA, V.CA = math.sin(V.ALPH), math.cos(V.ALPH)
    # BAS: RTOP = H / CA: RO = BOUT / SA
    V.RTOP = V.H / V.CA
    V.RO = V.BOUT / V.SA
    if V.RO >= V.RTOP:
        BADINPUT("outlet_half_width_m must be below the top radius")
    # BAS: REND = RO + CUT * (RTOP - RO)
    V.REND = V.RO + V.CUT * (V.RTOP - V.RO)
    # BAS L96-L103: rat-hole half-angle AR, given or from the top diameter
    if V.ARD > 0:
        V.AR = V.ARD * DEGRAD
    else:
        V.XO = V.BOUT / math.tan(V.ALPH)
        if not (2.0 * V.BOUT < V.DIA and V.DIA < 2.0 * V.H * math.tan(V.ALPH)):
            BADINPUT("rathole_top_diameter_m must lie between the outlet and the hopper top diameters")
        # BAS: AR = ATN((0.5# * DIA - BOUT) / (H - XO))
        V.AR = math.atan((0.5 * V.DIA - V.BOUT) / (V.H - V.XO))
    if not (0.0 < V.AR and V.AR < V.ALPH):
        BADINPUT("rat-hole half-angle must be in (0, alpha)")
    if V.TW - V.AR < 0.001:
        BADINPUT("no concave-down arc from the rat hole to the wall (wall contact angle must exceed "
                 "the rat-hole half-angle)")
    # BAS L105-L107: the rat-hole line Q0 + L D, its contact angle THC, the wall normal N(TW)
    V.QZ0, V.QX0 = V.BOUT, V.BOUT / math.tan(V.ALPH)
    V.DZ0, V.DX0, V.THC = math.sin(V.AR), math.cos(V.AR), V.AR
    V.NWZ, V.NWX = math.sin(V.TW), math.cos(V.TW)
    NC = V.NC
    # BAS L108: DIM EF(0 TO NC), EC(1 TO NC), THF(0 TO NC), ZFC(0 TO NC), XFC(0 TO NC), AFC(1 TO NC), BFC(0 TO NC), SGM(1 TO NC)
    V.EF, V.EC, V.THF, V.ZFC, V.XFC = zeros(0, NC), zeros(1, NC), zeros(0, NC), zeros(0, NC), zeros(0, NC)
    V.AFC, V.BFC, V.SGM = zeros(1, NC), zeros(0, NC), zeros(1, NC)


def FACES(V):
    # BAS L111-L149 (FACES): faces of equal crossing time of the characteristics on the top arc
    NC, EF, EC, TW, KR = V.NC, V.EF, V.EC, V.TW, V.KR
    # BAS: TT = RTOP: GOSUB ARCSOLVE
    V.TT = V.RTOP
    ARCSOLVE(V)
    THA, RA, DTHA, DZCA, DXCA, DRA = V.THA, V.RA, V.DTHA, V.DZCA, V.DXCA, V.DRA
    # BAS L115: DIM WCT(0 TO 2000), CCT(0 TO 2000)
    V.WCT, V.CCT = zeros(0, 2000), zeros(0, 2000)
    WCT, CCT = V.WCT, V.CCT
    # BAS L116-L128: the crossing-time density W = R (TW - THA) COS(TH) / (-B2) at 2001 points
    for K in range(0, 2001):
        # BAS: EK = K * (1# / 2000#): IF K = 2000 THEN EK = 1#
        EK = K * (1.0 / 2000.0)
        if K == 2000:
            EK = 1.0
        # BAS: TH = THA + EK * (TW - THA)
        TH = THA + EK * (TW - THA)
        STH, CTH = math.sin(TH), math.cos(TH)
        # BAS: THR = DTHA * (1# - EK)
        THR = DTHA * (1.0 - EK)
        ZR = DZCA + DRA * STH + RA * CTH * THR
        XR = DXCA + DRA * CTH - RA * STH * THR
        HH = CTH * XR + STH * ZR
        MM = CTH * ZR - STH * XR
        # BAS: B2 = -(HH * STH * KR + MM * CTH)
        B2 = -(HH * STH * KR + MM * CTH)
        if not (B2 < 0.0):
            BADINPUT("the rat hole's characteristics must all move towards the wall on the top "
                     "arc (b_hat < 0)")
        # BAS: WCT(K) = RA * (TW - THA) * CTH / (-B2)
        WCT[K] = RA * (TW - THA) * CTH / (-B2)
    # BAS L129-L130: its integral (trapezoids)
    CCT[0] = 0.0
    for K in range(1, 2001):
        # BAS: FOR K = 1 TO 2000: CCT(K) = CCT(K - 1) + 0.5# * (WCT(K) + WCT(K - 1)) / 2000#: NEXT K
        CCT[K] = CCT[K - 1] + 0.5 * (WCT[K] + WCT[K - 1]) / 2000.0
    # BAS L131-L146: faces at equal parts of the integral (linear interpolation of the inverse)
    JJ = 0
    for K in range(0, NC + 1):
        # BAS: XV = K * (CCT(2000) / NC)
        XV = K * (CCT[2000] / NC)
        if XV >= CCT[2000]:
            EF[K] = 1.0
        else:
            # BAS: WHILE CCT(JJ + 1) <= XV: JJ = JJ + 1: WEND
            while CCT[JJ + 1] <= XV:
                JJ = JJ + 1
            if CCT[JJ] == XV:
                EF[K] = JJ * (1.0 / 2000.0)
            else:
                # BAS: E0 = JJ * (1# / 2000#): E1 = (JJ + 1) * (1# / 2000#): IF JJ + 1 = 2000 THEN E1 = 1#
                E0 = JJ * (1.0 / 2000.0)
                E1 = (JJ + 1) * (1.0 / 2000.0)
                if JJ + 1 == 2000:
                    E1 = 1.0
                # BAS: SLP = (E1 - E0) / (CCT(JJ + 1) - CCT(JJ))
                SLP = (E1 - E0) / (CCT[JJ + 1] - CCT[JJ])
                # BAS: EF(K) = SLP * (XV - CCT(JJ)) + E0
                EF[K] = SLP * (XV - CCT[JJ]) + E0
    # BAS L147-L148: the end faces and the centres in eta
    EF[0] = 0.0
    EF[NC] = 1.0
    for K in range(1, NC + 1):
        # BAS: FOR K = 1 TO NC: EC(K) = 0.5# * (EF(K) + EF(K - 1)): NEXT K
        EC[K] = 0.5 * (EF[K] + EF[K - 1])


def ARCSOLVE(V):
    # BAS L151-L178 (ARCSOLVE): arc of march label TT by Newton-Raphson on U = (L, R, THETA_A)
    SA, TW = V.SA, V.TW
    # BAS L153-L157: the centred guess and the convergence scale
    V.RW = V.TT - 0.0
    V.UL = 0.0
    V.UR = V.RW
    if V.UR < 1e-12:
        V.UR = 1e-12
    # BAS: UR = UR * SA / SIN(TW): UT = 0#
    V.UR = V.UR * SA / math.sin(TW)
    V.UT = 0.0
    V.SCL = abs(V.RW)
    if abs(V.TT) > V.SCL:
        V.SCL = abs(V.TT)
    if V.SCL < 1e-300:
        V.SCL = 1e-300
    MJ, SOL = V.MJ, V.SOL
    # BAS L158-L170: Newton-Raphson iterations
    IT = 1
    while IT <= 50:
        ARCRESID(V)
        # BAS: DETJ = MJ(1, 1) * (MJ(2, 2) * MJ(3, 3) - MJ(2, 3) * MJ(3, 2)) - MJ(1, 2) * (MJ(2, 1) * MJ(3, 3) - MJ(2, 3) * MJ(3, 1)) + MJ(1, 3) * (MJ(2, 1) * MJ(3, 2) - MJ(2, 2) * MJ(3, 1))
        DETJ = (MJ[1][1] * (MJ[2][2] * MJ[3][3] - MJ[2][3] * MJ[3][2])
                - MJ[1][2] * (MJ[2][1] * MJ[3][3] - MJ[2][3] * MJ[3][1])
                + MJ[1][3] * (MJ[2][1] * MJ[3][2] - MJ[2][2] * MJ[3][1]))
        X = abs(V.UR)
        if X < 1.0:
            X = 1.0
        if abs(DETJ) < 1e-14 * X:
            BADINPUT("no arc on the rat hole: the contact conditions are singular")
        for K3 in range(1, 4):
            # BAS: FOR K3 = 1 TO 3: RHS(K3) = -FR(K3): NEXT K3
            V.RHS[K3] = -V.FR[K3]
        SOLVE3(V)
        # BAS L165-L166: damp the angle step
        if SOL[3] < -0.5:
            SOL[3] = -0.5
        if SOL[3] > 0.5:
            SOL[3] = 0.5
        # BAS: UL = UL + SOL(1): UR = UR + SOL(2): UT = UT + SOL(3)
        V.UL = V.UL + SOL[1]
        V.UR = V.UR + SOL[2]
        V.UT = V.UT + SOL[3]
        # BAS: IF ABS(SOL(1)) + ABS(SOL(2)) <= 1D-12 * SCL AND ABS(SOL(3)) <= 1D-12 THEN EXIT FOR
        if abs(SOL[1]) + abs(SOL[2]) <= 1e-12 * V.SCL and abs(SOL[3]) <= 1e-12:
            break
        IT += 1
    if IT > 50:
        BADINPUT("Newton-Raphson did not converge for an arc on the rat hole")
    # BAS L171-L173: derivatives along the label, DU/DT = -MJ^-1 FT
    ARCRESID(V)
    for K3 in range(1, 4):
        V.RHS[K3] = -V.FT[K3]
    SOLVE3(V)
    if not (V.UR > 0.0 and TW - V.UT >= 0.001):
        BADINPUT("no annulus arc on the rat hole (needs R > 0 and a turning angle of 0.0573 deg)")
    # BAS L175-L177: centre, radius, inner angle and their derivatives
    # BAS: ZCA = RW * SA - UR * NWZ: XCA = RW * CA - UR * NWX
    V.ZCA = V.RW * SA - V.UR * V.NWZ
    V.XCA = V.RW * V.CA - V.UR * V.NWX
    # BAS: DZCA = SA - SOL(2) * NWZ: DXCA = CA - SOL(2) * NWX
    V.DZCA = SA - SOL[2] * V.NWZ
    V.DXCA = V.CA - SOL[2] * V.NWX
    V.RA, V.THA, V.DRA, V.DTHA = V.UR, V.UT, SOL[2], SOL[3]


def ARCRESID(V):
    # BAS L180-L190 (ARCRESID): contact conditions FR(U), Jacobian MJ = DF/DU, FT = DF/DT
    FR, MJ, FT = V.FR, V.MJ, V.FT
    # BAS: DNZ = NWZ - SIN(UT): DNX = NWX - COS(UT)
    DNZ = V.NWZ - math.sin(V.UT)
    DNX = V.NWX - math.cos(V.UT)
    # BAS: FR(1) = RW * SA - QZ0 - UL * DZ0 - UR * DNZ
    FR[1] = V.RW * V.SA - V.QZ0 - V.UL * V.DZ0 - V.UR * DNZ
    # BAS: FR(2) = RW * CA - QX0 - UL * DX0 - UR * DNX
    FR[2] = V.RW * V.CA - V.QX0 - V.UL * V.DX0 - V.UR * DNX
    # BAS: FR(3) = UT - THC
    FR[3] = V.UT - V.THC
    # BAS: MJ(1, 1) = -DZ0: MJ(1, 2) = -DNZ: MJ(1, 3) = UR * COS(UT)
    MJ[1][1], MJ[1][2], MJ[1][3] = -V.DZ0, -DNZ, V.UR * math.cos(V.UT)
    # BAS: MJ(2, 1) = -DX0: MJ(2, 2) = -DNX: MJ(2, 3) = -(UR * SIN(UT))
    MJ[2][1], MJ[2][2], MJ[2][3] = -V.DX0, -DNX, -(V.UR * math.sin(V.UT))
    MJ[3][1], MJ[3][2], MJ[3][3] = 0.0, 0.0, 1.0
    FT[1], FT[2], FT[3] = V.SA, V.CA, 0.0


def SOLVE3(V):
    # BAS L192-L218 (SOLVE3): Gaussian elimination with partial pivoting, MJ SOL = RHS
    MJ, RHS, SOL, GA, GB = V.MJ, V.RHS, V.SOL, V.GA, V.GB
    for I3 in range(1, 4):
        for J3 in range(1, 4):
            GA[I3][J3] = MJ[I3][J3]
        GB[I3] = RHS[I3]
    # BAS L198-L212: elimination
    for K3 in range(1, 3):
        P3 = K3
        for I3 in range(K3 + 1, 4):
            # BAS: IF ABS(GA(I3, K3)) > ABS(GA(P3, K3)) THEN P3 = I3
            if abs(GA[I3][K3]) > abs(GA[P3][K3]):
                P3 = I3
        if P3 != K3:
            GA[K3], GA[P3] = GA[P3], GA[K3]
            GB[K3], GB[P3] = GB[P3], GB[K3]
        for I3 in range(K3 + 1, 4):
            # BAS: ML = GA(I3, K3) / GA(K3, K3)
            ML = GA[I3][K3] / GA[K3][K3]
            for J3 in range(K3, 4):
                # BAS: FOR J3 = K3 TO 3: GA(I3, J3) = GA(I3, J3) - ML * GA(K3, J3): NEXT J3
                GA[I3][J3] = GA[I3][J3] - ML * GA[K3][J3]
            # BAS: GB(I3) = GB(I3) - ML * GB(K3)
            GB[I3] = GB[I3] - ML * GB[K3]
    # BAS L213-L217: back substitution
    for I3 in range(3, 0, -1):
        S3 = GB[I3]
        for J3 in range(I3 + 1, 4):
            # BAS: FOR J3 = I3 + 1 TO 3: S3 = S3 - GA(I3, J3) * SOL(J3): NEXT J3
            S3 = S3 - GA[I3][J3] * SOL[J3]
        # BAS: SOL(I3) = S3 / GA(I3, I3)
        SOL[I3] = S3 / GA[I3][I3]


def ARCFACES(V):
    # BAS L220-L249 (ARCFACES): face angles and points, side-flux coefficients BFC(),
    # projected areas AFC(), first moments SGM() of the circular segments of the cells
    NC, EF, TW, KR = V.NC, V.EF, V.TW, V.KR
    THF, ZFC, XFC, AFC, BFC, SGM = V.THF, V.ZFC, V.XFC, V.AFC, V.BFC, V.SGM
    ZCA, XCA, RA, THA, DZCA, DXCA, DRA, DTHA = V.ZCA, V.XCA, V.RA, V.THA, V.DZCA, V.DXCA, V.DRA, V.DTHA
    # BAS L223-L233: faces
    for K in range(0, NC + 1):
        # BAS: THF(K) = THA + EF(K) * (TW - THA)
        THF[K] = THA + EF[K] * (TW - THA)
        STH, CTH = math.sin(THF[K]), math.cos(THF[K])
        # BAS: ZFC(K) = ZCA + RA * STH: XFC(K) = XCA + RA * CTH
        ZFC[K] = ZCA + RA * STH
        XFC[K] = XCA + RA * CTH
        # BAS: THR = DTHA * (1# - EF(K))
        THR = DTHA * (1.0 - EF[K])
        # BAS: ZR = DZCA + DRA * STH + RA * CTH * THR
        ZR = DZCA + DRA * STH + RA * CTH * THR
        # BAS: XR = DXCA + DRA * CTH - RA * STH * THR
        XR = DXCA + DRA * CTH - RA * STH * THR
        HH = CTH * XR + STH * ZR
        MM = CTH * ZR - STH * XR
        # BAS: B2 = -(HH * STH * KR + MM * CTH): BFC(K) = ZFC(K) * B2
        B2 = -(HH * STH * KR + MM * CTH)
        BFC[K] = ZFC[K] * B2
    # BAS L234-L248: cells
    for K in range(1, NC + 1):
        # BAS: AFC(K) = 0.5# * ZFC(K) * ZFC(K) - 0.5# * ZFC(K - 1) * ZFC(K - 1)
        AFC[K] = 0.5 * ZFC[K] * ZFC[K] - 0.5 * ZFC[K - 1] * ZFC[K - 1]
        DZ = ZFC[K] - ZFC[K - 1]
        DX = XFC[K] - XFC[K - 1]
        # BAS: CH = SQR(DZ * DZ + DX * DX)
        CH = math.sqrt(DZ * DZ + DX * DX)
        # BAS: DTH = THF(K) - THF(K - 1)
        DTH = THF[K] - THF[K - 1]
        # BAS: NZ = SIN(0.5# * (THF(K) + THF(K - 1))): ZM = 0.5# * (ZFC(K) + ZFC(K - 1))
        NZ = math.sin(0.5 * (THF[K] + THF[K - 1]))
        ZM = 0.5 * (ZFC[K] + ZFC[K - 1])
        SEGM = 0.0
        if DTH != 0.0:
            HALF = 0.5 * DTH
            SH = math.sin(HALF)
            RS = CH / (2.0 * SH)
            DMS = DMSIN(DTH)
            # BAS: SEGA = 0.5# * RS * RS * DMS
            SEGA = 0.5 * RS * RS * DMS
            # BAS: SOFF = RS * RS * RS * (2# / 3# * (SH * SH * SH) - COS(HALF) * 0.5# * DMS)
            SOFF = RS * RS * RS * (2.0 / 3.0 * (SH * SH * SH) - math.cos(HALF) * 0.5 * DMS)
            # BAS: SEGM = SEGA * ZM + SOFF * NZ
            SEGM = SEGA * ZM + SOFF * NZ
        SGM[K] = SEGM


def _courant_of_faces(NC, BB, AA):
    """The Courant loop of the program on one arc (BAS L276-L280 and L344-L348)."""
    CMAX = 0.0
    for K in range(1, NC + 1):
        OU = 0.0
        if -BB[K] > 0.0:
            OU = -BB[K]
        if BB[K - 1] > 0.0:
            OU = OU + BB[K - 1]
        NU = OU / AA[K]
        if NU > CMAX:
            CMAX = NU
    return CMAX


def GRID(V):
    # BAS L251-L311 (GRID)
    NC = V.NC
    # BAS L256-L257: a given number of steps against the memory limit, before the arcs
    # BAS: MEMB = 8# * 7# * (NA + 1#) * (NC + 1#)
    V.MEMB = 8.0 * 7.0 * (V.NA + 1.0) * (V.NC + 1.0)
    if V.MEMB > 1073741824.0:
        BADINPUT("n_cells and n_arcs need" + STR(INT(V.MEMB / 1048576.0)) + " MB of arrays, above "
                 "the 1024 MB this program allows")
    # BAS L258-L259: DIM TJ(0 TO NC)
    V.TJ = zeros(0, NC)
    TJ = V.TJ
    # BAS: TJ(0) = RTOP: NJ = NC
    TJ[0] = V.RTOP
    V.NJ = NC
    # BAS L260-L264: steps above the arrival, the cell the jump crosses at Courant number 1
    for I in range(0, NC):
        V.TT = TJ[I]
        ARCSOLVE(V)
        ARCFACES(V)
        # BAS: TJ(I + 1) = TJ(I) - AFC(I + 1) / (-BFC(I + 1))
        TJ[I + 1] = TJ[I] - V.AFC[I + 1] / (-V.BFC[I + 1])
        # BAS: IF TJ(I + 1) <= REND THEN NJ = 0: EXIT FOR
        if TJ[I + 1] <= V.REND:
            V.NJ = 0
            break
    NJ = V.NJ
    # BAS L267: DIM SMP(0 TO 119), CSM(0 TO 119), CUM(0 TO 119)
    V.SMP, V.CSM, V.CUM = zeros(0, 119), zeros(0, 119), zeros(0, 119)
    SMP, CSM, CUM = V.SMP, V.CSM, V.CUM
    # BAS L268-L272: 120 sample labels below arc NJ, geometric towards the outlet-edge label RO
    # BAS: DHI = TJ(NJ) - RO: DLO = REND - RO
    V.DHI = TJ[NJ] - V.RO
    V.DLO = V.REND - V.RO
    for I in range(0, 120):
        # BAS: TS = I * (1# / 119#): IF I = 119 THEN TS = 1#
        TS = I * (1.0 / 119.0)
        if I == 119:
            TS = 1.0
        # BAS: SMP(I) = RO + DHI * EXPD(TS * LOG(DLO / DHI))
        SMP[I] = V.RO + V.DHI * EXPD(TS * math.log(V.DLO / V.DHI))
    # BAS L273-L282: Courant number per unit step on each sample arc
    for I in range(0, 120):
        V.TT = SMP[I]
        ARCSOLVE(V)
        ARCFACES(V)
        # BAS: NU = OU / AFC(K): IF NU > CMAX THEN CMAX = NU
        CSM[I] = _courant_of_faces(NC, V.BFC, V.AFC)
    # BAS L283-L284: its integral (trapezoids)
    CUM[0] = 0.0
    for I in range(1, 120):
        # BAS: FOR I = 1 TO 119: CUM(I) = CUM(I - 1) + 0.5# * (CSM(I) + CSM(I - 1)) * (SMP(I - 1) - SMP(I)): NEXT I
        CUM[I] = CUM[I - 1] + 0.5 * (CSM[I] + CSM[I - 1]) * (SMP[I - 1] - SMP[I])
    # BAS L285-L287: NBAUTO = -INT(-(CUM(119) / 0.8#)): IF NBAUTO < 12 THEN NBAUTO = 12
    V.NBAUTO = int(-INT(-(CUM[119] / 0.8)))
    if V.NBAUTO < 12:
        V.NBAUTO = 12
    # BAS: NAUTO = NJ + NBAUTO
    V.NAUTO = NJ + V.NBAUTO
    V.NAIN = V.NA
    if V.NA == 0:
        V.NA = V.NAUTO
    NA = V.NA
    # BAS L288-L289: refuse, before DIM, a grid whose march arrays would exceed 1 GiB
    # BAS: MEMB = 8# * 7# * (NA + 1#) * (NC + 1#)
    V.MEMB = 8.0 * 7.0 * (NA + 1.0) * (V.NC + 1.0)
    if V.MEMB > 1073741824.0:
        BADINPUT("n_cells and n_arcs need" + STR(INT(V.MEMB / 1048576.0)) + " MB of arrays, above "
                 "the 1024 MB this program allows")
    # BAS L290-L291: NB = NA - NJ, at least one step below the arrival
    V.NB = NA - NJ
    NB = V.NB
    if NB < 1:
        BADINPUT("n_arcs makes the explicit march unstable (it leaves no step below the arrival of "
                 "the jump from the top corner); use n_arcs = 0 (automatic: about"
                 + STR(V.NAUTO) + " steps)")
    # BAS L292-L293: DIM TL(0 TO NA), the steps above the arrival
    V.TL = zeros(0, NA)
    TL = V.TL
    for I in range(0, NJ + 1):
        # BAS: FOR I = 0 TO NJ: TL(I) = TJ(I): NEXT I
        TL[I] = TJ[I]
    # BAS L294-L310: labels below equidistributing the integral (linear interpolation)
    # BAS: STP = (CUM(119) - 0#) / NB
    V.STP = (CUM[119] - 0.0) / NB
    JJ = 0
    for I in range(0, NB + 1):
        # BAS: XV = I * STP + 0#: IF I = NB THEN XV = CUM(119)
        XV = I * V.STP + 0.0
        if I == NB:
            XV = CUM[119]
        if XV >= CUM[119]:
            TL[NJ + I] = SMP[119]
        else:
            # BAS: WHILE CUM(JJ + 1) <= XV: JJ = JJ + 1: WEND
            while CUM[JJ + 1] <= XV:
                JJ = JJ + 1
            if CUM[JJ] == XV:
                TL[NJ + I] = SMP[JJ]
            else:
                # BAS: SLP = (SMP(JJ + 1) - SMP(JJ)) / (CUM(JJ + 1) - CUM(JJ))
                SLP = (SMP[JJ + 1] - SMP[JJ]) / (CUM[JJ + 1] - CUM[JJ])
                # BAS: TL(NJ + I) = SLP * (XV - CUM(JJ)) + SMP(JJ)
                TL[NJ + I] = SLP * (XV - CUM[JJ]) + SMP[JJ]
    # BAS: TL(NJ) = TJ(NJ): TL(NA) = REND
    TL[NJ] = TJ[NJ]
    TL[NA] = V.REND


def COEFFS(V):
    # BAS L313-L353 (COEFFS)
    NA, NC, TL = V.NA, V.NC, V.TL
    # BAS L314-L316: the arrays
    V.A, V.BF, V.W = zeros2(NA, 1, NC), zeros2(NA - 1, 0, NC), zeros2(NA - 1, 1, NC)
    V.ZFA, V.XFA, V.SGA = zeros2(NA, 0, NC), zeros2(NA, 0, NC), zeros2(NA, 1, NC)
    V.PZC, V.PXC, V.PRA, V.PTHA = zeros(0, NA), zeros(0, NA), zeros(0, NA), zeros(0, NA)
    A, BF, W, ZFA, XFA, SGA = V.A, V.BF, V.W, V.ZFA, V.XFA, V.SGA
    # BAS L317-L325: every arc: its parameters, face points, areas, side fluxes, segments
    for I in range(0, NA + 1):
        V.TT = TL[I]
        ARCSOLVE(V)
        ARCFACES(V)
        # BAS: PZC(I) = ZCA: PXC(I) = XCA: PRA(I) = RA: PTHA(I) = THA
        V.PZC[I], V.PXC[I], V.PRA[I], V.PTHA[I] = V.ZCA, V.XCA, V.RA, V.THA
        for K in range(0, NC + 1):
            ZFA[I][K] = V.ZFC[K]
            XFA[I][K] = V.XFC[K]
            if I < NA:
                BF[I][K] = V.BFC[K]
        for K in range(1, NC + 1):
            A[I][K] = V.AFC[K]
            SGA[I][K] = V.SGM[K]
    # BAS L326-L338: cell volumes per radian: quadrilateral (Pappus) + upper - lower segment
    for I in range(0, NA):
        for K in range(1, NC + 1):
            Z0, X0, Z1, X1 = ZFA[I + 1][K - 1], XFA[I + 1][K - 1], ZFA[I + 1][K], XFA[I + 1][K]
            Z2, X2, Z3, X3 = ZFA[I][K], XFA[I][K], ZFA[I][K - 1], XFA[I][K - 1]
            PM = 0.0
            # BAS: PM = PM + (Z0 + Z1) * (Z0 * X1 - Z1 * X0)
            PM = PM + (Z0 + Z1) * (Z0 * X1 - Z1 * X0)
            PM = PM + (Z1 + Z2) * (Z1 * X2 - Z2 * X1)
            PM = PM + (Z2 + Z3) * (Z2 * X3 - Z3 * X2)
            # BAS: PM = PM + (Z3 + Z0) * (Z3 * X0 - Z0 * X3)
            PM = PM + (Z3 + Z0) * (Z3 * X0 - Z0 * X3)
            # BAS: W(I, K) = GAM * (PM / 6# + SGA(I, K) - SGA(I + 1, K))
            W[I][K] = V.GAM * (PM / 6.0 + SGA[I][K] - SGA[I + 1][K])
    # BAS L339-L352: a given number of steps must keep the Courant number at most 1 below the
    # arrival
    if V.NAIN > 0:
        V.NUMAX = 0.0
        # BAS: FOR I = NJ TO NA - 1
        for I in range(V.NJ, NA):
            CMAX = _courant_of_faces(NC, BF[I], A[I])
            # BAS: NU = (TL(I) - TL(I + 1)) * CMAX: IF NU > NUMAX THEN NUMAX = NU
            NU = (TL[I] - TL[I + 1]) * CMAX
            if NU > V.NUMAX:
                V.NUMAX = NU
        if V.NUMAX > 1.0 + 1e-12:
            BADINPUT("n_arcs makes the explicit march unstable (largest Courant number above 1); use "
                     "n_arcs = 0 (automatic: about" + STR(V.NAUTO) + " steps)")


def MARCH(V):
    # BAS L355-L382 (MARCH)
    NA, NC, A, BF, W, R = V.NA, V.NC, V.A, V.BF, V.W, V.TL
    # BAS L359: DIM SIG(0 TO NA, 1 TO NC), PHF(0 TO NC), WFLX(0 TO NA - 1)
    V.SIG, V.PHF, V.WFLX = zeros2(NA, 1, NC), zeros(0, NC), zeros(0, NA - 1)
    SIG, PHF, WFLX = V.SIG, V.PHF, V.WFLX
    # BAS: FOR K = 1 TO NC: SIG(0, K) = SIGTOP: NEXT K
    for K in range(1, NC + 1):
        SIG[0][K] = V.SIGTOP
    # BAS L361-L366: the free-surface value; every face must carry flux towards the wall
    # BAS: SB0 = T / KR
    V.SB0 = V.T / V.KR
    for I in range(0, NA):
        for K in range(0, NC + 1):
            if BF[I][K] > 0.0:
                BADINPUT("the march needs every face to carry flux towards the wall (B <= 0)")
    V.NUMAX = 0.0
    for I in range(0, NA):
        # BAS: DR = TL(I) - TL(I + 1)
        DR = R[I] - R[I + 1]
        # BAS: PHF(0) = DR * (-BF(I, 0)) * SB0
        PHF[0] = DR * (-BF[I][0]) * V.SB0
        # BAS L371-L379: the sweep: old content out up to A, the rest of the outflow from the new
        for K in range(1, NC + 1):
            # BAS: DK = DR * (-BF(I, K)): AK = A(I, K)
            DK = DR * (-BF[I][K])
            AK = A[I][K]
            # BAS: KEEP = AK - DK: IF KEEP < 0# THEN KEEP = 0#
            KEEP = AK - DK
            if KEEP < 0.0:
                KEEP = 0.0
            # BAS: OUTK = DK: IF AK < DK THEN OUTK = AK
            OUTK = DK
            if AK < DK:
                OUTK = AK
            # BAS: IMPK = DK - AK: IF IMPK < 0# THEN IMPK = 0#
            IMPK = DK - AK
            if IMPK < 0.0:
                IMPK = 0.0
            # BAS: SIG(I + 1, K) = (KEEP * SIG(I, K) + W(I, K) + PHF(K - 1)) / (A(I + 1, K) + IMPK)
            SIG[I + 1][K] = (KEEP * SIG[I][K] + W[I][K] + PHF[K - 1]) / (A[I + 1][K] + IMPK)
            # BAS: PHF(K) = OUTK * SIG(I, K) + IMPK * SIG(I + 1, K)
            PHF[K] = OUTK * SIG[I][K] + IMPK * SIG[I + 1][K]
            # BAS: NU = DK / AK: IF NU > NUMAX THEN NUMAX = NU
            NU = DK / AK
            if NU > V.NUMAX:
                V.NUMAX = NU
        # BAS: WFLX(I) = -PHF(NC)
        WFLX[I] = -PHF[NC]


def RESULTS(V):
    # BAS L384-L434 (RESULTS): returns the text of OUTPATH$
    P = PrintFile()
    NA, NC, SIG, A, TL, T, KR = V.NA, V.NC, V.SIG, V.A, V.TL, V.T, V.KR
    # BAS L386-L408: header (program, inputs, derived values)
    P.PRINT("# psarc legacy QB64 program ", CASENAME, ".bas: ", PROGTITLE, ", explicit PSA march")
    for name, value in (("phi_deg", V.PHI), ("phi_w_deg", V.PHIW), ("rho_kg_m3", V.RHO),
                        ("cohesion_Pa", V.COH), ("J", V.JIN), ("g", V.GRAV), ("alpha_deg", V.ALD),
                        ("height_m", V.H), ("outlet_half_width_m", V.BOUT),
                        ("rathole_half_angle_deg", V.ARD), ("rathole_top_diameter_m", V.DIA),
                        ("apex_cutoff", V.CUT), ("surcharge_Pa", V.OP)):
        P.PRINT("# input " + name, end="")
        P.PRINT_USING(F, value)
    P.PRINT("# input state ", V.ST_)
    P.PRINT("# input n_cells", end="")
    P.PRINT_USING(FI, NC)
    P.PRINT("# input n_arcs", end="")
    P.PRINT_USING(FI, V.NAIN)
    for name, fmt, value in (("J", F, V.JMAT), ("beta_rad", F, V.BETA), ("T_Pa", F, T),
                             ("rathole_half_angle_rad", F, V.AR), ("n_arcs", FI, NA),
                             ("max_courant", F, V.NUMAX)):
        P.PRINT("# derived " + name, end="")
        P.PRINT_USING(fmt, value)
    # BAS L409-L422: wall table, one line per arc
    P.PRINT("# table wall")
    P.PRINT("# columns arc r_m t_m x_m z_m sigma_R_Pa sigma_theta_Pa sigma_w_Pa tau_w_Pa "
            "sigma_R_axis_Pa vertical_force_N")
    CB, SB = math.cos(V.BETA), math.sin(V.BETA)
    VF = 2.0 * PI
    for I in range(0, NA + 1):
        SRW = SIG[I][NC]
        STW = KR * SIG[I][NC]
        # BAS: SWE = STW * CB * CB + SRW * SB * SB
        SWE = STW * CB * CB + SRW * SB * SB
        # BAS: TAUW = ABS(STW - SRW) * SB * CB
        TAUW = abs(STW - SRW) * SB * CB
        FS = 0.0
        for K in range(1, NC + 1):
            FS = FS + A[I][K] * SIG[I][K]
        RW = TL[I] - 0.0
        P.PRINT_USING(FI, I, end="")
        # BAS: PRINT #1, USING F$; RW; TL(I); RW * CA; RW * SA; SRW - T; STW - T; SWE - T; TAUW; SIG(I, 1) - T; VF * FS
        P.PRINT_USING(F, RW, TL[I], RW * V.CA, RW * V.SA, SRW - T, STW - T, SWE - T, TAUW,
                      SIG[I][1] - T, VF * FS)
    # BAS L423-L432: field table, one line per arc and cell
    P.PRINT("# table field")
    P.PRINT("# columns arc cell r_m t_m eta theta_rad z_m x_m sigma_R_Pa sigma_theta_Pa")
    EC, TW = V.EC, V.TW
    for I in range(0, NA + 1):
        for K in range(1, NC + 1):
            # BAS: TH = PTHA(I) + EC(K) * (TW - PTHA(I))
            TH = V.PTHA[I] + EC[K] * (TW - V.PTHA[I])
            # BAS: ZC = PZC(I) + PRA(I) * SIN(TH): XC = PXC(I) + PRA(I) * COS(TH)
            ZC = V.PZC[I] + V.PRA[I] * math.sin(TH)
            XC = V.PXC[I] + V.PRA[I] * math.cos(TH)
            P.PRINT_USING(FI, I, K - 1, end="")
            # BAS: PRINT #1, USING F$; TL(I) - 0#; TL(I); EC(K); TH; ZC; XC; SIG(I, K) - T; KR * SIG(I, K) - T
            P.PRINT_USING(F, TL[I] - 0.0, TL[I], EC[K], TH, ZC, XC, SIG[I][K] - T, KR * SIG[I][K] - T)
    return P.text()


def run(answers, out_path=None, V=None):
    """Run the program on its answers (a path, the text, the list of entries, or an Answers).

    Returns ``(text, V)``: the text of the output file ``rathole3d.out`` and the program's
    variables (``V.SIG`` etc., QBasic index ranges). Writes the text to ``out_path`` if given
    (the bytes QB64 writes: CRLF, ``D`` exponents). ``V``: the variables ARGS has set (the
    command-line path, :func:`psarc.legacy.main`).

    Raises
    ------
    LegacyInputError
        (a ValueError) where the program stops at BADINPUT with exit code 2.
    AnswersError
        (a ValueError) where it stops at BADANSWERS with exit code 1 (too few answers).
    """
    # BAS L18-L28: main program (GOSUB ARGS: psarc.legacy.main, before run)
    if V is None:
        V = new_vars()
    V.NQ = 0
    # BAS: DIM FR(1 TO 3), FT(1 TO 3), MJ(1 TO 3, 1 TO 3), RHS(1 TO 3), SOL(1 TO 3), GA(1 TO 3, 1 TO 3), GB(1 TO 3)
    V.FR, V.FT, V.RHS, V.SOL, V.GB = zeros(1, 3), zeros(1, 3), zeros(1, 3), zeros(1, 3), zeros(1, 3)
    V.MJ, V.GA = zeros2(3, 1, 3), zeros2(3, 1, 3)
    ANS = answers if isinstance(answers, Answers) else Answers(answers)
    INPUTS(V, ANS)
    MATERIAL(V)
    GEOMETRY(V)
    FACES(V)
    GRID(V)
    COEFFS(V)
    MARCH(V)
    text = RESULTS(V)
    if out_path is not None:
        with open(out_path, "w", encoding="ascii", newline="") as fh:
            fh.write(text)
    return text, V
